"""The simulated pinch (MuJoCo cloth lock) holds by Coulomb friction: a held cloth that outpulls
it slips out of the fingers, and the lock's state says so (the hanging bench tells a slip from the
tree's own release by it); a firmer grip carries more; a watch beside the walk stops it at a slip."""

from __future__ import annotations

import pytest

from skills.force_tracking_enclose.tests.test_enclose import PATH, enclose, grasp_then, strip_setup


@pytest.mark.parametrize("slip_friction, grip_n, slips", [(None, 10.0, False), (0.4, 10.0, True), (0.4, 40.0, False)])
def test_a_pull_past_the_pinchs_friction_slips_out_and_the_watch_stops_the_walk(slip_friction, grip_n, slips,
                                                                                tmp_path, vtbt_harness):
    """The stiff strip pulls ~10 N as the walk stretches it: past 0.4 x 2 x 10 N the pinch lets go
    and reports that it slipped (the fingers did not open) until they reopen; a 40 N grip holds it,
    as does a pinch with no friction limit. ``cloth_held`` with ``watch`` in parallel with the walk
    (as the hanging tree has it) stops the walk at the slip, and its ``slipped`` lets the tree take
    the branch for a slip; where the strip holds, the walk finishes."""
    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.robot.interfaces import ClothLock, Gripper

    (tmp_path / "path.yaml").write_text(PATH)
    b = MujocoBackend(robot=strip_setup(tmp_path / "s", 2e5, slip_friction) + "/setup.yaml")
    watch = {"skill": "cloth_held", "params": {"pads": [], "locks": ["cloth_lock"], "hold_s": 0.0, "watch": True},
             "outputs": {"slipped": "{slipped}"}}
    walk = enclose("fixed", str(tmp_path / "path.yaml"))
    after_a_slip = {"sequence": [{"condition": "{slipped}"}, {"set": {"went_on": True}}]}
    tree = grasp_then({"fallback": [{"parallel": [walk, watch], "success": "one"}, after_a_slip]}, grip_n)
    tree["blackboard"].update(slipped=False, went_on=False)
    res = vtbt_harness.run_tree(tree, backend=b, max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    walked = len(res.outputs["trajectory"])  # points of the path walked: all 10 of its 8.6 cm when held
    assert res.outputs["slipped"] == res.outputs["went_on"] == slips, res.outputs
    assert (walked < 10) == slips, walked  # a slip stopped the walk before its end
    state = b.robot.part("cloth_lock", ClothLock).state()
    if not slips:
        assert state.locked and not state.slipped, state
        return
    assert not state.locked and state.slipped, state
    b.run_until(b.robot.part("gripper", Gripper).open())
    b.advance(0.1)
    assert not b.robot.part("cloth_lock", ClothLock).state().slipped
