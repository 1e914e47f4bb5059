"""Keeping the walk clear of the hanger's free arm.

The path is the demonstration's relative to the grasp, so a shirt grasped further in carries it
that much nearer the free arm: walked as it is, the gripper runs into the arm under its tip
(measured on the soft shirts, grasped 4 cm further in than the demonstration: 1.7 cm under it).
The hanger is known (the other hand holds it), so each waypoint is pushed out of a tube around the
arm, in the walk's plane, before the arm goes there; waypoints outside it are left as they are.
"""

from __future__ import annotations

import numpy as np


def clear_of_segment(x: np.ndarray, a: np.ndarray, b: np.ndarray, clearance_m: float) -> np.ndarray:
    """``x`` (2,) moved out to ``clearance_m`` from the segment ``a``-``b`` along the line from its
    nearest point there (around a tip, the path bends round it); unchanged if already that far.
    A point on the segment itself goes out below it (-z), where the shirt hangs."""
    x, a, b = (np.asarray(v, float) for v in (x, a, b))
    if clearance_m <= 0:
        return x
    ab = b - a
    t = float(np.clip(np.dot(x - a, ab) / max(float(np.dot(ab, ab)), 1e-18), 0.0, 1.0))
    q = a + t * ab
    d = x - q
    dist = float(np.linalg.norm(d))
    if dist >= clearance_m:
        return x
    if dist < 1e-9:
        n = np.array([ab[1], -ab[0]]) if np.linalg.norm(ab) > 1e-12 else np.array([0.0, -1.0])
        d = n if n[1] < 0 or (n[1] == 0 and n[0] < 0) else -n
        dist = float(np.linalg.norm(d))
    return q + d * (clearance_m / dist)
