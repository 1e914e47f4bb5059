"""The simulated pinch (MuJoCo cloth lock): a held cloth that outpulls the pinch's friction slips
out of the fingers, and the lock's state says so - the hanging bench tells a slip from the tree's
own release by it."""

from __future__ import annotations

import pytest

from skills.force_tracking_enclose.tests.test_enclose import PATH, enclose, grasp_then, strip_setup


@pytest.mark.parametrize("slip_force_n", [None, 0.5])
def test_a_pull_past_the_pinchs_friction_slips_out_and_the_lock_says_so(slip_force_n, tmp_path, vtbt_harness):
    """The cloth lock lets go when the held cloth outpulls the pinch, and reports that it slipped
    (the fingers did not open) until they reopen; without a limit the stretched strip stays held."""
    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.robot.interfaces import ClothLock, Gripper

    (tmp_path / "path.yaml").write_text(PATH)
    b = MujocoBackend(robot=strip_setup(tmp_path / "s", 2e5, slip_force_n) + "/setup.yaml")
    vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"))), backend=b, max_time_s=60)
    state = b.robot.part("cloth_lock", ClothLock).state()
    if slip_force_n is None:
        assert state.locked and not state.slipped, state
        return
    assert not state.locked and state.slipped, state
    b.run_until(b.robot.part("gripper", Gripper).open())
    b.advance(0.1)
    assert not b.robot.part("cloth_lock", ClothLock).state().slipped
