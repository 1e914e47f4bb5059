"""The garment edge per height from an RGB-D frame: a known cut-out shape in front of a wall."""

from __future__ import annotations

import numpy as np
import pytest

from vtbt.perception.edge_profile import Box, edge_drift, edge_point, edge_profile, frame_points
from vtbt.robot.messages import CameraFrame


def true_edge(z):
    """A shoulder that slopes up and in above z 0.45, a straight side seam below it."""
    return np.where(z > 0.45, 0.70 + 0.8 * (z - 0.45), 0.70)


def shirt_in_front_of_a_wall(W=320, H=240, f=300.0):
    """The station's camera pose (0.6, -1.1, 0.6), looking +y: cloth in the plane y = 0 right of
    its edge (x < 0.95, 0.30 < z < 0.60), a wall at y = 0.5 everywhere else."""
    K = np.array([[f, 0, W / 2], [0, f, H / 2], [0, 0, 1.0]])
    X_WC = np.eye(4)
    X_WC[:3, :3] = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], float)  # columns: optical x right, y down, z forward (+y world)
    X_WC[:3, 3] = [0.6, -1.1, 0.45]
    v, u = np.mgrid[0:H, 0:W]
    ray = np.stack([(u - K[0, 2]) / f, (v - K[1, 2]) / f, np.ones_like(u, float)], -1)  # optical, z = 1
    d_world = ray @ X_WC[:3, :3].T
    t_cloth = (0.0 - X_WC[1, 3]) / d_world[..., 1]  # optical depth of the cloth plane
    P = X_WC[:3, 3] + t_cloth[..., None] * d_world
    cloth = (P[..., 0] > true_edge(P[..., 2])) & (P[..., 0] < 0.95) & (P[..., 2] > 0.30) & (P[..., 2] < 0.60)
    depth = np.where(cloth, t_cloth, (0.5 - X_WC[1, 3]) / d_world[..., 1]).astype(np.float32)
    return CameraFrame(stamp_s=0.0, rgb=np.zeros((H, W, 3), np.uint8), depth_m=depth, K=K, X_WC=X_WC)


def test_edge_profile_finds_the_cut_out_edge_and_not_the_wall():
    frame = shirt_in_front_of_a_wall()
    P = frame_points(frame, Box((0.52, -0.10, 0.25), (1.0, 0.04, 0.62)))
    assert len(P) and np.all(np.abs(P[:, 1]) < 1e-6)  # the wall behind is outside the box
    heights = np.round(np.arange(0.55, 0.32, -0.01), 3)
    x = edge_profile(P, heights)
    pixel_m = 1.1 / 300.0  # one pixel at the cloth's distance
    assert np.allclose(x, true_edge(heights), atol=2 * pixel_m)
    assert np.all(np.isnan(edge_profile(P, np.array([0.20, 0.70]))))  # no cloth there
    assert np.allclose(edge_profile(P, heights[:3], side=1), 0.95, atol=2 * pixel_m)
    drift = edge_drift(heights, x, 0.02)
    # the side seam: the edge stays put; the shoulder: a 4 cm window moves it 3.2 cm
    assert drift[heights == 0.40][0] < 2 * pixel_m and drift[heights == 0.52][0] == pytest.approx(0.032, abs=2 * pixel_m)
    assert np.isnan(drift[0]) and np.isnan(drift[-1])  # the window runs out of the profile


def test_edge_profile_refuses_what_it_cannot_use():
    frame = shirt_in_front_of_a_wall()
    with pytest.raises(ValueError, match="every lower bound"):
        Box((0.5, 0.1, 0.3), (1.0, -0.1, 0.6))
    with pytest.raises(ValueError, match="no depth"):
        frame_points(CameraFrame(0.0, frame.rgb, None, frame.K, frame.X_WC), Box((0, -1, 0), (1, 1, 1)))
    with pytest.raises(ValueError, match="side must be"):
        edge_profile(np.zeros((1, 3)), np.array([0.0]), side=0)


def test_edge_point_gives_the_edge_its_depth():
    P = frame_points(shirt_in_front_of_a_wall(), Box((0.52, -0.10, 0.25), (1.0, 0.04, 0.62)))
    pixel_m = 1.1 / 300.0
    e = edge_point(P, 0.40)
    assert e[0] == pytest.approx(0.70, abs=2 * pixel_m) and e[1] == pytest.approx(0.0, abs=1e-6) and e[2] == 0.40
    # a fold 5 cm behind, hanging 2 cm further out: the edge is the fold's, at its depth, not the plane's
    fold = np.array([[0.68 + 0.002 * i, 0.05, 0.40 + 0.001 * j] for i in range(5) for j in range(-3, 4)])
    e = edge_point(np.vstack([P, fold]), 0.40)
    assert e[0] == pytest.approx(0.68) and e[1] == pytest.approx(0.05)
    assert edge_point(P, 0.70) is None  # no cloth at that height
    with pytest.raises(ValueError, match="side must be"):
        edge_point(P, 0.40, side=0)
