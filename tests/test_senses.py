"""Simulated senses against MuJoCo physics: tactile pads on cloth and rigid objects, touch arrays,
RGB-D cameras."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from vtbt.backends.mujoco.backend import MujocoBackend
from vtbt.perception.tactile import contact_mask, edge_pose, ssim

HERE = Path(__file__).parent / "robots"
R_TOOL_X = np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]])  # tool along +x, fingers along world y


def _rot_y(deg):
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def pinch_cloth(tilt_deg=0.0, x_tcp=0.645, force_n=10.0):
    """Close the pads on the vertical left edge of a hanging cloth; returns (backend, empty frame)."""
    b = MujocoBackend(robot=str(HERE / "cloth_pinch"))
    b.start(0)
    arm, grip, pad = b.robot.parts["arm"], b.robot.parts["gripper"], b.robot.parts["left_pad"]
    assert b.run_until(grip.open()).state == "succeeded"
    empty = pad.read()
    X = np.eye(4)
    X[:3, :3] = R_TOOL_X @ _rot_y(tilt_deg)  # tilting about the pad normal turns the edge in the pad
    X[:3, 3] = [x_tcp - 0.1, 0.0, 0.42]
    ik = arm.ik(X)
    assert ik.success
    assert b.run_until(arm.move_joints(ik.q)).state == "succeeded"
    X[:3, 3] = [x_tcp, 0.0, 0.42]
    assert b.run_until(arm.move_linear(X, 0.05)).state == "succeeded"
    b.run_until(grip.grasp(force_n, 0.03), 2000)
    for _ in range(200):
        b.step()
    return b, empty


def true_edge(b, pad):
    """The cloth's left-edge vertices, seen in the pad image: (offset m along u, angle to v)."""
    d = b.data
    R = d.cam_xmat[pad.cam].reshape(3, 3)
    p = (d.flexvert_xpos[0:9] - d.cam_xpos[pad.cam]) @ R  # the grid's first column is the edge
    u, v = p[:, 0], -p[:, 1]  # image u = camera x, v = -camera y (metres from the centre)
    near = np.abs(v) < 0.012
    slope, icpt = np.polyfit(v[near], u[near], 1)  # u = slope * v + icpt
    angle = float(np.arctan(slope))
    return icpt * np.cos(angle), angle


def test_cloth_between_the_pads_is_clearly_distinct_from_the_empty_pad():
    b, empty = pinch_cloth()
    pad = b.robot.parts["left_pad"]
    b.data.time += 0.0  # (rates) the next read is a fresh frame: time moved on during the pinch
    pressed = pad.read()
    assert pressed.contact and pressed.normal_force_n > 1.0
    fresh_empty = b.robot.parts["left_pad"].gel.render(np.zeros((240, 320), np.float32), np.zeros(2))[0]
    same = ssim(empty.image, fresh_empty)  # two empty frames differ only by sensor noise
    gap = same - ssim(empty.image, pressed.image)
    assert same > 0.9
    assert gap >= 0.3, gap


@pytest.mark.parametrize("tilt_deg,x_tcp", [(0.0, 0.645), (12.0, 0.643), (-15.0, 0.647)])
def test_cloth_edge_pose_is_recovered(tilt_deg, x_tcp):
    b, empty = pinch_cloth(tilt_deg, x_tcp)
    pad = b.robot.parts["left_pad"]
    frame = pad.read()
    est = edge_pose(contact_mask(frame.image, empty.image), pad.cfg.m_per_px)
    off, ang = true_edge(b, pad)
    assert est.found and est.covered == 1  # cloth lies toward the fingertips
    assert abs(est.offset_m - off) <= 1e-3, (est.offset_m, off)
    assert abs(np.degrees(est.angle_rad - ang)) <= 5.0, (np.degrees(est.angle_rad), np.degrees(ang))


def test_marker_displacement_grows_with_shear():
    """A held block pulled along the pad plane with a growing force (the block's weight aside)."""
    b = MujocoBackend(robot="gen3_table")
    b.start(0)
    arm, grip, pad = b.robot.parts["arm"], b.robot.parts["gripper"], b.robot.parts["left_pad"]
    b.run_until(grip.open())
    X = np.eye(4)
    X[:3, :3] = np.diag([1.0, -1, -1])
    X[:3, 3] = [0.5, -0.15, 0.14]
    assert b.run_until(arm.move_joints(arm.ik(X).q)).state == "succeeded"
    X[2, 3] = 0.02
    assert b.run_until(arm.move_linear(X, 0.05)).state == "succeeded"
    assert b.run_until(grip.grasp(30.0)).state == "succeeded"
    X[2, 3] = 0.10
    assert b.run_until(arm.move_linear(X, 0.05)).state == "succeeded"
    block = mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_BODY, "block")
    means, shears = [], []
    for f in (0.0, 1.0, 2.0, 3.0, 4.0):
        b.data.xfrc_applied[block, :3] = [f, 0, 0]  # along the pad plane (fingers close along y)
        for _ in range(150):
            b.step()
        fr = pad.read()
        means.append(float(np.linalg.norm(fr.marker_disp_px, axis=1).mean()))
        shears.append(float(np.linalg.norm(fr.shear_force_n)))
    assert all(a < c for a, c in zip(means, means[1:])), means
    assert all(a < c for a, c in zip(shears, shears[1:])), shears
    gain = pad.cfg.marker_gain_px_per_n
    for m, s in zip(means, shears):  # mean displacement = gain x shear until markers saturate
        assert abs(m - gain * s) <= 0.05 * gain * s + 0.1, (m, gain * s)


def test_marker_displacement_saturates():
    from vtbt.backends.mujoco.gelsight import GelConfig, GelSightModel

    g = GelSightModel(GelConfig(noise_std=0.0))
    ind = np.zeros((240, 320), np.float32)
    ind[60:180, 80:240] = 5e-4
    disp = [np.linalg.norm(g.render(ind, np.array([f, 0.0]))[2], axis=1).max() for f in (1, 4, 50)]
    assert disp[0] < disp[1] and disp[2] == pytest.approx(g.cfg.marker_max_px, rel=1e-3)


def test_touch_array_reports_exactly_the_links_in_contact():
    b = MujocoBackend(robot=str(HERE / "touch_hand"))
    b.start(0)
    for _ in range(200):
        b.step()
    touch = b.robot.parts["touch"].read()
    assert touch.touched.tolist() == [False, True, False, True]
    assert touch.force_n[3] == pytest.approx(0.002 * 9.81, rel=0.02)  # 2 g ball, above 0.01 N


def test_depth_back_projects_to_the_true_point():
    b = MujocoBackend(robot="gen3_table")
    b.start(0)
    cam = b.robot.parts["overhead"]
    f = cam.capture(depth=True, segmentation=True)
    assert f.K[0, 0] == pytest.approx(615, abs=1.0)  # RealSense D435 colour at 640 x 480
    top = np.array([0.5, -0.15, 0.04])  # centre of the block's top face
    p_C = np.linalg.inv(f.X_WC) @ np.append(top, 1.0)
    u, v, _ = f.K @ (p_C[:3] / p_C[2])
    z = float(f.depth_m[int(round(v)), int(round(u))])
    ray = np.linalg.inv(f.K) @ np.array([round(u), round(v), 1.0])
    p_W = f.X_WC @ np.append(ray * z, 1.0)
    assert np.linalg.norm(p_W[:3] - top) < 0.005
    block = [k for k, n in f.objects.items() if n == "block"][0]
    mask = f.segmentation == block
    assert 500 < mask.sum() < 5000  # a 4 cm block seen from 1.2 m at 615 px focal length
    vs, us = np.nonzero(mask)
    assert abs(us.mean() - u) < 2 and abs(vs.mean() - v) < 2


def test_sensors_run_at_their_own_rate():
    b = MujocoBackend(robot="kinova_gen3_2f85")
    b.start(0)
    pad = b.robot.parts["left_pad"]
    a = pad.read()
    b.step()
    assert pad.read() is a  # 2 ms later: the same 30 Hz frame
    for _ in range(17):  # 34 ms later: a new one
        b.step()
    c = pad.read()
    assert c is not a and c.stamp_s - a.stamp_s >= 1 / 30


def test_training_after_rendering_in_one_process_does_not_crash():
    """llvmpipe (EGL on CPU) then triton (torch's optimizers) used to segfault: see backends/mujoco/gl.py."""
    import subprocess
    import sys

    code = ("from vtbt.backends.mujoco.backend import MujocoBackend\n"
            "b = MujocoBackend(robot='gen3_table'); b.start(0); b.robot.parts['overhead'].capture()\n"
            "import torch; p = torch.zeros(2, requires_grad=True); torch.optim.Adam([p]).step(); print('ok')\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and "ok" in p.stdout, p.stderr[-2000:]


def test_labelled_cloth_regions_get_their_own_masks():
    """The cloth's left strip and right strip, seen by a camera facing it; an occluder hides a corner."""
    b = MujocoBackend(robot=str(HERE / "cloth_pinch"))
    b.start(0)
    for _ in range(250):  # let it hang
        b.step()
    cam = b.robot.parts["front"]
    left = np.arange(0, 4 * 9)  # grid columns 0-3 (vertex id = column * 9 + row)
    right = np.arange(9 * 9, 13 * 9)  # columns 9-12
    f = cam.capture(regions={"left": ("cloth", left), "right": ("cloth", right)})
    cloth = f.segmentation == [k for k, n in f.objects.items() if n == "flex:cloth"][0]
    L, R = f.regions["left"], f.regions["right"]
    assert L.sum() > 1000 and R.sum() > 1000
    assert not (L & R).any() and (L <= cloth).all() and (R <= cloth).all()
    # each mask lies where its vertices project
    for mask, ids in ((L, left), (R, right)):
        pc = (b.data.flexvert_xpos[ids] - f.X_WC[:3, 3]) @ f.X_WC[:3, :3]
        u = (pc @ f.K.T)[:, 0] / pc[:, 2]
        us = np.nonzero(mask)[1]
        assert u.min() - 3 <= us.min() and us.max() <= u.max() + 3
    # the occluder in front of the right strip hides part of it: moved away, exactly those pixels come back
    occ = f.segmentation == [k for k, n in f.objects.items() if n == "world"][0]
    box = mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_GEOM, "occluder")
    b.model.geom_pos[box] = [5.0, -0.2, 0.40]
    b.step()
    g = cam.capture(regions={"right": ("cloth", right)})
    hidden = g.regions["right"] & ~R
    assert hidden.sum() > 50 and occ[hidden].mean() > 0.95
