"""collar_margin measures the paper's safety margin from the simulated shirt, once, at the trigger height."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vtbt.perception.enclosure import safety_margin

STATION = Path(__file__).resolve().parents[1] / "robots" / "tshirt_hanging" / "setup.yaml"


def _tree(height_m: float) -> dict:
    return {"tree": "measure", "root": {"parallel": [
        {"skill": "collar_margin", "params": {"height_m": height_m},
         "outputs": {"margin_m": "{margin_m}", "free_arm_inside": "{inside}"}},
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
    assert res.outputs["inside"] == 0.0  # the settled start hangs below the other arm


def test_the_free_arm_is_inside_a_shirt_draped_on_both_arms(vtbt_harness, as_built):
    from vtbt.backends.mujoco.backend import MujocoBackend

    b = MujocoBackend(robot=str(STATION))
    as_built(b)  # both shoulders on the arms: no half-inserted start
    res = vtbt_harness.run_tree(_tree(0.01), backend=b, max_time_s=1.0)
    assert res.status == "SUCCESS", res.reason
    assert res.outputs["inside"] == 1.0


def test_no_margin_while_the_tool_is_below_the_tip(vtbt_harness):
    res = vtbt_harness.run_tree(_tree(0.0), robot=str(STATION), max_time_s=1.0)  # 0: the tip's height
    assert res.status == "SUCCESS", res.reason
    assert "margin_m" not in res.outputs and "inside" not in res.outputs
