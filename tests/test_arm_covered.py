"""arm_covered judges the enclosing from the front camera, on the simulated hanging station."""

from __future__ import annotations

from pathlib import Path

STATION = Path(__file__).resolve().parents[1] / "robots" / "tshirt_hanging" / "setup.yaml"
ARM = {"root": [0.70, 0.0, 0.70], "tip": [0.53, 0.0, 0.65], "reference": "{bare}"}  # the held hanger's free arm
READY = {"skill": "move_to_pose", "inputs": {"position": [0.46, -0.03, 0.46], "rpy_deg": [0.0, 90.0, 0.0]}}
LOOK = {"skill": "look_at", "params": {"camera": "front"}, "outputs": {"frame": "{bare}"}}
CHECK = {"skill": "arm_covered", "inputs": ARM, "outputs": {"covered": "{covered}"}}


def test_the_bare_free_arm_of_the_half_inserted_start_fails(vtbt_harness):
    tree = {"tree": "look", "root": {"sequence": [READY, LOOK, {"skill": "wait", "params": {"duration_s": 0.5}}, CHECK]}}
    res = vtbt_harness.run_tree(tree, robot=str(STATION), max_time_s=20.0)
    assert res.status == "FAILURE" and "bare" in res.reason, res.reason
    assert res.outputs["covered"] == 0.0


def _bare_then_built(vtbt_harness, as_built):
    """A station backend whose next episode has the shirt as built, and the camera's frame of the
    half-inserted start (the bare arm) as the reference."""
    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.robot.interfaces import Camera

    b = MujocoBackend(robot=str(STATION))
    vtbt_harness.run_tree({"tree": "look", "root": {"sequence": [READY]}}, backend=b, max_time_s=20.0)
    bare = b.robot.part("front", Camera).capture(depth=True)
    as_built(b)
    return b, bare


def test_a_shirt_on_both_arms_covers_the_free_arm(vtbt_harness, as_built):
    b, bare = _bare_then_built(vtbt_harness, as_built)
    tree = {"tree": "look", "root": {"sequence": [READY, CHECK]}}
    res = vtbt_harness.run_tree(tree, backend=b, blackboard={"bare": bare}, max_time_s=20.0)
    assert res.status == "SUCCESS", res.reason
    assert res.outputs["covered"] == 1.0


def test_the_robot_in_the_way_is_not_taken_for_the_shirt(vtbt_harness):
    tree = {"tree": "look", "root": {"sequence": [READY, LOOK, {"skill": "move_joints"}, CHECK]}}
    res = vtbt_harness.run_tree(tree, robot=str(STATION), max_time_s=20.0)  # back at home, the arm blocks the view
    assert res.status == "FAILURE" and "hidden" in res.reason, res.reason


def _guard(after_z_m: float) -> dict:
    guard = {"skill": "arm_covered", "params": {"after_z_m": after_z_m, "delay_s": 0.2},
             "inputs": ARM, "outputs": {"covered": "{covered}"}}
    return {"tree": "watch", "root": {"sequence": [READY, LOOK, {"parallel": [
        guard, {"skill": "wait", "params": {"duration_s": 1.0}}], "success": "one"}]}}


def test_as_a_guard_it_waits_for_the_rise_then_fails_on_a_bare_arm(vtbt_harness):
    low = vtbt_harness.run_tree(_guard(0.9), robot=str(STATION), max_time_s=25.0)  # the tool never gets that high
    assert low.status == "SUCCESS" and "covered" not in low.outputs, low.reason
    high = vtbt_harness.run_tree(_guard(0.3), robot=str(STATION), max_time_s=25.0)  # at ready (z 0.46) it is
    assert high.status == "FAILURE" and "bare" in high.reason, high.reason
    assert high.outputs["covered"] == 0.0


def test_as_a_guard_over_a_covered_arm_it_lets_the_walk_go_on(vtbt_harness, as_built):
    b, bare = _bare_then_built(vtbt_harness, as_built)
    tree = _guard(0.3)
    tree["root"]["sequence"].remove(LOOK)
    res = vtbt_harness.run_tree(tree, backend=b, blackboard={"bare": bare}, max_time_s=25.0)
    assert res.status == "SUCCESS", res.reason  # the wait ended the parallel: the guard stayed RUNNING
    assert res.outputs["covered"] == 1.0
