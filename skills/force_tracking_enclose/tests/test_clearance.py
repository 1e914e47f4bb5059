"""Keeping a walk clear of the hanger's free arm: the geometry alone."""

from __future__ import annotations

import numpy as np

from skills.force_tracking_enclose.clearance import clear_of_segment

CENTRE, TIP = np.array([0.17, 0.05]), np.array([0.0, 0.0])  # an arm sloping down to its tip at the origin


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
