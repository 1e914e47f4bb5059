"""retrace_path walks a recorded trajectory backwards to its start, on the simulated Gen3."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from skills.retrace_path.behaviour import back_along

STATION = Path(__file__).resolve().parents[1] / "robots" / "tshirt_hanging" / "setup.yaml"
TOOL = [0.0, 90.0, 0.0]


def test_back_along_thins_the_points_and_ends_at_the_first():
    pts = np.array([[0.0, 0.0], [0.01, 0.0], [0.02, 0.0], [0.03, 0.0], [0.04, 0.01], [0.05, 0.02]])
    back = back_along(pts, 0.025)
    assert np.allclose(back[0], pts[-1]) and np.allclose(back[-1], pts[0])
    assert all(np.linalg.norm(a - b) >= 0.025 - 1e-12 for a, b in zip(back[:-2], back[1:-1]))
    assert np.allclose(back_along(pts[:1], 0.03), pts[:1])


def test_it_brings_the_tool_back_where_the_walk_began(vtbt_harness, monkeypatch):
    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.backends.mujoco.parts import MujocoArm
    from vtbt.robot.messages import LINEAR_SETTLE_TIMEOUT_S
    from vtbt.robot.interfaces import Arm

    b = MujocoBackend(robot=str(STATION))
    y = -0.03
    walk = [[0.46, 0.46], [0.43, 0.50], [0.40, 0.55], [0.40, 0.60]]  # left of the hanging shirt, in front of it
    there = [{"skill": "move_to_pose", "params": {"linear": True, "speed_m_s": 0.1},
              "inputs": {"position": [x, y, z], "rpy_deg": TOOL}} for x, z in walk]
    tree = {"tree": "there_and_back", "root": {"sequence": there + [
        {"skill": "retrace_path", "params": {"plane_y": y, "step_m": 0.03, "speed_m_s": 0.1}, "inputs": {"trajectory": walk},
         "outputs": {"reached": "{back}"}}]}}
    moves = []
    move_linear = MujocoArm.move_linear

    def recorded(arm, X_WT, **kwargs):
        moves.append({"tolerance_m": None, "settle_timeout_s": LINEAR_SETTLE_TIMEOUT_S, **kwargs})
        return move_linear(arm, X_WT, **kwargs)

    monkeypatch.setattr(MujocoArm, "move_linear", recorded)
    res = vtbt_harness.run_tree(tree, backend=b, max_time_s=40.0)
    assert res.status == "SUCCESS", res.reason
    tool = b.robot.part("arm", Arm).fk()[:3, 3]
    assert np.linalg.norm(tool - [0.46, y, 0.46]) < 0.005, tool
    assert np.allclose(res.outputs["back"], tool, atol=1e-6)
    # the way back settles as the walk does: a shirt that holds the arm 2 mm off a point does not abort it
    back = moves[len(walk):]
    assert back and all(m["tolerance_m"] == 0.003 and m["settle_timeout_s"] == 5.0 for m in back), back
    assert all(m["tolerance_m"] is None for m in moves[:len(walk)])  # move_to_pose stays strict


def test_a_malformed_trajectory_fails_with_its_shape(vtbt_harness):
    tree = {"tree": "bad", "root": {"skill": "retrace_path", "inputs": {"trajectory": [[0.4, 0.5, 0.6]]}}}
    res = vtbt_harness.run_tree(tree, robot=str(STATION), max_time_s=5.0)
    assert res.status == "FAILURE" and "(x, z)" in res.reason, res.reason
