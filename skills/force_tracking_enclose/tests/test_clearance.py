"""Keeping a walk clear of the hanger's free arm: the geometry alone."""

from __future__ import annotations

import numpy as np
import pytest

from skills.force_tracking_enclose.clearance import clear_of_segment

CENTRE, TIP = np.array([0.17, 0.05]), np.array([0.0, 0.0])  # an arm sloping down to its tip at the origin
ZERO = np.zeros(2)


def distance_to_arm(x: np.ndarray) -> float:
    ab = TIP - CENTRE
    t = np.clip(np.dot(x - CENTRE, ab) / np.dot(ab, ab), 0.0, 1.0)
    return float(np.linalg.norm(x - (CENTRE + t * ab)))


def test_a_path_passing_under_the_tip_is_bent_round_it_and_left_alone_elsewhere():
    """A path rising leftwards past the tip 1.7 cm under it (the soft shirts' grasp 4 cm further in)."""
    path = np.stack([np.linspace(0.12, -0.12, 97), np.linspace(-0.06, 0.04, 97)], axis=1)
    cleared = np.array([clear_of_segment(p, CENTRE, TIP, 0.035) for p in path])
    before = np.array([distance_to_arm(p) for p in path])
    after = np.array([distance_to_arm(p) for p in cleared])
    assert before.min() < 0.02  # it would have run into the arm
    assert after.min() > 0.035 - 1e-9
    far = before >= 0.035
    assert far.sum() > 10 and np.allclose(cleared[far], path[far])  # the rest walked as it was
    assert np.allclose(after[~far], 0.035)  # moved only onto the tube's edge, no further
    step = np.linalg.norm(np.diff(path, axis=0), axis=1).max()
    # no jump: round the tip a step is stretched by clearance / distance (here 3.5 / 0.9 cm)
    assert np.linalg.norm(np.diff(cleared, axis=0), axis=1).max() < 0.035 / before.min() * 1.2 * step


def test_a_point_on_the_arm_goes_out_below_it_and_no_clearance_changes_nothing():
    on = CENTRE + 0.5 * (TIP - CENTRE)
    out = clear_of_segment(on, CENTRE, TIP, 0.03)
    assert abs(distance_to_arm(out) - 0.03) < 1e-9 and out[1] < on[1]
    assert np.array_equal(clear_of_segment(on, CENTRE, TIP, 0.0), on)


def test_the_gripper_behind_the_tool_point_is_kept_clear_too():
    """A gripper reaching 15 cm back along the tool's axis (-x here; here all of it, tool point to
    palm, is kept clear): a tool point right of the tip and under the arm's height at the tip puts the
    gripper into the arm (soft small, seed 0: its palm 33 N on the free arm), though the tool point
    itself is 1.5 cm clear of it."""
    from skills.force_tracking_enclose.clearance import clear_of_arm, segments_distance

    back = np.array([-0.15, 0.0])
    x = np.array([0.02, -0.01])  # 2 cm right of the tip, 1 cm under it
    assert distance_to_arm(x) > 0.01 and segments_distance(x, x + back, CENTRE, TIP) < 0.011
    out, side = clear_of_arm(x, CENTRE, TIP, 0.04, ZERO, back)
    assert out[0] == x[0] and out[1] < x[1] and side == -1  # straight down, under the arm
    assert 0.04 <= segments_distance(out, out + back, CENTRE, TIP) < 0.04 + 0.0011  # no further than it must
    tool_only = clear_of_segment(x, CENTRE, TIP, 0.04)  # the tool point alone goes only out to the tube round the arm,
    assert segments_distance(tool_only, tool_only + back, CENTRE, TIP) < 0.04  # its palm still inside it
    over = np.array([0.10, 0.06])  # carried back over the arm: goes up, not down through it
    lifted, side = clear_of_arm(over, CENTRE, TIP, 0.04, ZERO, back)
    assert side == 1 and lifted[1] > over[1] and segments_distance(lifted, lifted + back, CENTRE, TIP) >= 0.04
    left = np.array([-0.06, 0.0])  # left of the tip, the gripper further left: clear, as it is
    kept, side = clear_of_arm(left, CENTRE, TIP, 0.04, ZERO, back)
    assert np.array_equal(kept, left) and side == 0
    assert np.array_equal(clear_of_arm(x, CENTRE, TIP, 0.0, ZERO, back)[0], x)  # no clearance: as walked
    # a path rising leftwards under the tip stays under it round the tip: no step jumps over the arm
    path = np.stack([np.linspace(0.05, -0.08, 131), np.linspace(-0.01, 0.01, 131)], axis=1)
    side, walked, sides = 0, [], set()
    for p in path:
        q, side = clear_of_arm(p, CENTRE, TIP, 0.04, ZERO, back, side)
        walked.append(q)
        sides.add(side)
    walked = np.array(walked)
    assert sides == {-1, 0} and (walked[:, 1] <= path[:, 1]).all()  # moved down only, never over the arm
    # (the path steps 1 mm; up the tip's left side the moved path climbs, but never jumps the arm's 4 cm)
    assert np.linalg.norm(np.diff(walked, axis=0), axis=1).max() < 0.02
    assert min(segments_distance(q, q + back, CENTRE, TIP) for q in walked) >= 0.04 - 1e-9
    # crossing segments are 0 apart
    assert segments_distance(np.array([-1.0, 0.0]), np.array([1.0, 0.0]), np.array([0.0, -1.0]), np.array([0.0, 1.0])) == 0


def test_fingers_coming_at_the_hook_are_drawn_back_along_the_tool_axis():
    """The carry back over the free arm, 36 cm above a grasp 5 cm right of the demonstration's, ends
    with the fingers in the hook's stem (the medium's bench run 5: a finger 32 N on it). Drawn back
    along the tool's axis (+x here), each waypoint stops where the fingers' front is 1 cm from the
    stem's axis, no nearer; the height is kept, and waypoints already clear walk as they were."""
    from skills.force_tracking_enclose.clearance import back_off, segments_distance

    stem = (np.array([0.70, 0.70]), np.array([0.70, 0.78]))
    axis = np.array([1.0, 0.0])
    near, far = np.array([-0.05, 0.0]), np.array([0.01, 0.0])  # the 2F-140's fingers about the tool point
    path = np.stack([np.linspace(0.60, 0.72, 13), np.full(13, 0.73)], axis=1)
    kept = np.array([back_off(p, *stem, 0.01, near, far, axis) for p in path])
    gap = np.array([segments_distance(p + near, p + far, *stem) for p in kept])
    assert (gap >= 0.01 - 1e-9).all() and (gap < 0.01 + 0.0011).any()  # clear, and no further than it must
    clear = np.array([segments_distance(p + near, p + far, *stem) for p in path]) >= 0.01
    assert clear.sum() == 9 and np.array_equal(kept[clear], path[clear])
    assert np.allclose(kept[~clear][:, 0], 0.68, atol=0.0011) and np.array_equal(kept[:, 1], path[:, 1])
    assert np.array_equal(back_off(path[-1], *stem, 0.0, near, far, axis), path[-1])  # off: as walked
    above = np.array([0.70, 0.80])  # over the stem's top by more than the clearance: as it is
    assert np.array_equal(back_off(above, *stem, 0.01, near, far, axis), above)


def test_a_palm_given_back_to_front_is_refused_at_its_line(tmp_path):
    from vtbt.bt.loader import load_tree
    from vtbt.errors import TreeLoadError

    tree = tmp_path / "t.yaml"
    tree.write_text("tree: t\nroot:\n  skill: force_tracking_enclose\n  params:\n    demo: d.npz\n"
                    "    palm_m: [0.15, 0.05]\n  inputs: {x_grasp: \"{g}\", hanger_centre: \"{c}\", free_tip: \"{t}\"}\n")
    with pytest.raises(TreeLoadError, match=r"t.yaml:6.*param 'palm_m' \[0.15, 0.05\]: from and to"):
        load_tree(str(tree))
    tree.write_text(tree.read_text().replace("palm_m: [0.15, 0.05]", "fingers_m: [-0.05, 0.01]"))
    with pytest.raises(TreeLoadError, match=r"t.yaml:6.*param 'fingers_m' \[-0.05, 0.01\]: how far behind"):
        load_tree(str(tree))
    tree.write_text(tree.read_text().replace("fingers_m: [-0.05, 0.01]", "shift_bounds_from: 41\n    shift_lo_m: [0.0, 0.01]"))
    with pytest.raises(TreeLoadError, match=r"t.yaml:7.*param 'shift_lo_m' \[0.0, 0.01\]: each axis at most shift_hi_m's"):
        load_tree(str(tree))


def test_the_move_clear_is_the_least_whole_step_a_scan_finds():
    """The bisection over step counts lands on the step a 1 mm scan from the start would stop at
    (the distance is convex in the move, so the too-near steps are one run from 0), for random
    tool points, gripper segments and directions round the arm and the hook's stem."""
    from skills.force_tracking_enclose.clearance import _moved_clear, segments_distance

    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(400):
        x = rng.uniform(-0.12, 0.12, 2)
        near, far = rng.uniform(-0.15, 0.05, 2), rng.uniform(-0.15, 0.05, 2)
        a, b = rng.uniform(-0.1, 0.1, 2), rng.uniform(-0.1, 0.1, 2)
        u = rng.normal(size=2)
        u /= np.linalg.norm(u)
        c = rng.uniform(0.01, 0.06)
        if segments_distance(x + near, x + far, a, b) >= c:
            continue
        scan = next((x + u * (k * 0.001) for k in range(1, 401)
                     if segments_distance(x + u * (k * 0.001) + near, x + u * (k * 0.001) + far, a, b) >= c), x + u * 0.4)
        assert np.allclose(_moved_clear(x, a, b, c, near, far, u, 0.001, 0.4), scan, atol=1e-12)
        checked += 1
    assert checked > 100
