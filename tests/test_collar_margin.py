"""collar_margin measures the paper's safety margin from the simulated shirt, once, at the trigger height."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vtbt.perception.enclosure import safety_margin

STATION = Path(__file__).resolve().parents[1] / "robots" / "tshirt_hanging" / "setup.yaml"


def _tree(height_m: float) -> dict:
    return {"tree": "measure", "root": {"parallel": [
        {"skill": "collar_margin", "params": {"height_m": height_m},
         "outputs": {"margin_m": "{margin_m}", "free_arm_inside": "{inside}", "collar_at_top": "{top}"}},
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
    assert res.outputs["top"] == "short"


def test_the_free_arm_is_inside_a_shirt_draped_on_both_arms(vtbt_harness, as_built):
    from vtbt.backends.mujoco.backend import MujocoBackend

    b = MujocoBackend(robot=str(STATION))
    as_built(b)  # both shoulders on the arms: no half-inserted start
    res = vtbt_harness.run_tree(_tree(0.01), backend=b, max_time_s=1.0)
    assert res.status == "SUCCESS", res.reason
    assert res.outputs["inside"] == 1.0 and res.outputs["top"] == "inside"


def test_no_margin_while_the_tool_is_below_the_tip(vtbt_harness):
    res = vtbt_harness.run_tree(_tree(0.0), robot=str(STATION), max_time_s=1.0)  # 0: the tip's height
    assert res.status == "SUCCESS", res.reason
    assert "margin_m" not in res.outputs and "inside" not in res.outputs and "top" not in res.outputs


def test_how_the_collar_passed_the_arm_tells_the_failures_apart():
    from vtbt.backends.mujoco.garments import SHIRTS, Hanger, shirt_mesh
    from vtbt.perception.enclosure import arm_enclosure, collar_pass

    h, shirt = Hanger(), SHIRTS["medium"]
    mesh = shirt_mesh(shirt, h)
    c, tip = np.array(h.centre), np.array(h.tip(-1))

    def passed(dx: float, dy: float, dz: float = 0.0) -> str:
        V = mesh.points + [dx, dy, dz]
        return collar_pass(arm_enclosure(V, mesh.triangles, c, tip), safety_margin(V[mesh.neckline(shirt)], tip))

    assert passed(0.0, 0.0) == "inside"  # as built: draped over both arms
    assert passed(0.0, 0.05) == "short"  # off the arm, and its collar ends inside the tip
    out = -0.15  # the whole shirt 15 cm out: its collar's end is past the tip
    assert passed(out, 0.05) == "behind" and passed(out, -0.05) == "in front"
    assert passed(out, 0.0, 0.3) == "clear"
