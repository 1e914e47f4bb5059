"""collar_margin measures the paper's safety margin from the simulated shirt, once, at the trigger height."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vtbt.perception.enclosure import collar_layers, safety_margin

STATION = Path(__file__).resolve().parents[1] / "robots" / "tshirt_hanging" / "setup.yaml"


def _tree(height_m: float) -> dict:
    return {"tree": "measure", "root": {"parallel": [
        {"skill": "collar_margin", "params": {"height_m": height_m},
         "outputs": {"margin_m": "{margin_m}", "collar_layers_m": "{layers}", "straddles": "{straddles}"}},
        {"skill": "wait", "params": {"duration_s": 0.2}},
    ], "success": "one"}}


def test_margin_is_the_collar_past_the_tip_when_the_tool_is_high_enough(vtbt_harness):
    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.robot.interfaces import SceneTruth

    b = MujocoBackend(robot=str(STATION))
    res = vtbt_harness.run_tree(_tree(0.01), backend=b, max_time_s=1.0)  # the tool is above 1 cm at once
    assert res.status == "SUCCESS", res.reason
    t = b.robot.part("truth", SceneTruth).read()
    want = safety_margin(t.vertices["shirt"][np.asarray(t.labels["neckline"])], t.points["left_tip"])
    assert res.outputs["margin_m"] < -0.1  # at the start the collar is far inside the free tip
    assert abs(res.outputs["margin_m"] - want) < 0.01  # measured 0.2 s earlier, the shirt barely moved
    # the settled start hangs from the clamp, right of and below the free arm: no layer beside it
    assert res.outputs["layers"] == [None, None] and res.outputs["straddles"] is False


def test_no_margin_while_the_tool_is_below_the_tip(vtbt_harness):
    res = vtbt_harness.run_tree(_tree(0.0), robot=str(STATION), max_time_s=1.0)  # 0: the tip's height
    assert res.status == "SUCCESS", res.reason
    assert "margin_m" not in res.outputs and "straddles" not in res.outputs


CENTRE, TIP = np.array([0.70, 0.0, 0.70]), np.array([0.53, 0.0, 0.65])


def _collar(front_y: float, back_y: float, drop_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """A collar stretched along the free arm, 1 cm above it: front layer, back layer, a seam corner."""
    xs = np.linspace(0.56, 0.68, 5)
    z = lambda x: CENTRE[2] + (x - CENTRE[0]) / (TIP[0] - CENTRE[0]) * (TIP[2] - CENTRE[2]) + 0.01 - drop_m
    pts = [(x, front_y, z(x)) for x in xs] + [(x, back_y, z(x)) for x in xs] + [(0.55, 0.03, z(0.55))]
    return np.array(pts), np.array([-1] * 5 + [1] * 5 + [0])


def test_collar_layers_tell_a_neck_hole_around_the_arm_from_one_beside_it():
    around = collar_layers(*_collar(-0.02, 0.012), CENTRE, TIP)
    assert around.straddles and abs(around.front_m + 0.02) < 1e-9 and abs(around.back_m - 0.012) < 1e-9
    both_in_front = collar_layers(*_collar(-0.02, -0.004), CENTRE, TIP)
    assert not both_in_front.straddles and both_in_front.back_m < 0  # the seam corner (y +0.03) is no layer
    below = collar_layers(*_collar(-0.02, 0.012, drop_m=0.2), CENTRE, TIP)
    assert below.front_m is None and below.back_m is None and not below.straddles
