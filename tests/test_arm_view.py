"""The camera check of the enclosing: the free hanger arm still bare, or cloth over it."""

from __future__ import annotations

import numpy as np

from vtbt.perception.arm_view import arm_pixels, arm_view

K = np.array([[615.0, 0.0, 320.0], [0.0, 615.0, 240.0], [0.0, 0.0, 1.0]])
# a camera 1 m in front of the hanger plane (y = 0), looking along +y; optical x right, y down, z forward
X_WC = np.eye(4)
X_WC[:3, :3] = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
X_WC[:3, 3] = [0.6, -1.0, 0.65]
ROOT, TIP = np.array([0.70, 0.0, 0.70]), np.array([0.53, 0.0, 0.65])
GREY, BLUE = (150, 150, 155), (70, 120, 200)


def scene(over: tuple[int, int, int] | None = None, near_m: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """RGB and depth of the grey arm against a dark wall; ``over``: a sheet of that colour 1 cm in
    front of the arm; ``near_m``: something that far from the camera over the image's left half."""
    rgb = np.full((480, 640, 3), 30, np.uint8)
    depth = np.full((480, 640), 3.0, np.float32)
    for u, v, z in arm_pixels(K, X_WC, ROOT, TIP, tuple(np.linspace(0, 1, 60)), depth.shape, 0):
        rgb[v - 3: v + 4, u - 3: u + 4] = GREY
        depth[v - 3: v + 4, u - 3: u + 4] = z - 0.007
    if over is not None:
        rgb[150:330, :] = over
        depth[150:330, :] = np.minimum(depth[150:330, :], 0.983)
    if near_m is not None:
        rgb[:, :293] = (90, 90, 90)
        depth[:, :293] = near_m
    return rgb, depth


def test_the_bare_arm_is_not_covered_and_a_shirt_over_it_is():
    ref, _ = scene()
    rgb, depth = scene()
    bare = arm_view(rgb, depth, ref, K, X_WC, ROOT, TIP)
    assert bare.judged == 4 and bare.covered == 0.0
    for colour in (BLUE, (60, 60, 70)):  # a coloured shirt, and a dark grey one like the stiff small shirt
        rgb, depth = scene(over=colour)
        v = arm_view(rgb, depth, ref, K, X_WC, ROOT, TIP)
        assert v.judged == 4 and v.covered == 1.0, v


def test_something_far_nearer_than_a_shirt_on_the_arm_is_not_judged():
    ref, _ = scene()
    rgb, depth = scene(near_m=0.5)  # the robot's arm across the tip's half of the view
    v = arm_view(rgb, depth, ref, K, X_WC, ROOT, TIP)
    assert v.judged == 2 and v.covered == 0.0  # the two points it leaves are still bare
    rgb, depth = scene(near_m=0.5)
    depth[:] = 0.5
    assert arm_view(rgb, depth, ref, K, X_WC, ROOT, TIP).judged == 0


def test_points_behind_the_camera_or_outside_the_image_are_skipped():
    away = X_WC.copy()
    away[:3, 3] = [0.6, 1.0, 0.65]  # behind the hanger, still looking +y: the arm is behind the camera
    assert arm_pixels(K, away, ROOT, TIP, (0.7, 0.8, 0.9), (480, 640), 1) == []
    narrow = K.copy()
    narrow[0, 0] = narrow[1, 1] = 20000.0  # so narrow a view that the arm's points fall outside
    assert arm_pixels(narrow, X_WC, ROOT, TIP, (0.7, 0.8, 0.9), (480, 640), 1) == []
