"""Keeping the walk clear of the hanger's free arm.

The path is the demonstration's relative to the grasp, so a shirt grasped further in carries it
that much nearer the free arm: walked as it is, the gripper runs into the arm under its tip
(measured on the soft shirts, grasped 4 cm further in than the demonstration: 1.7 cm under it).
The hanger is known (the other hand holds it), so each waypoint is pushed out of a tube around the
arm, in the walk's plane, before the arm goes there; waypoints outside it are left as they are.

The tool point is not all of the gripper: the 2F-140's fingers (2.4 cm thick in the plane) reach
5 cm back along the tool's axis and its palm (7 cm thick) 5-15 cm, so a tool point right of the
tip and a few centimetres under the arm's height puts the palm into the arm (measured on soft
small at a search line of 0.55 m, seed 0: the palm pressed 33 N on the free arm and held the walk
back; at 0.41 the right finger, 25 N). ``clear_of_arm`` keeps the palm clear as well: the tool point
goes down under the arm (or up over it, if it is above), no further than it must.

Nor is the free arm all of the hanger. The carry back over the arm ends a fixed distance left of
the grasp, so a grasp further right ends it at the hook's stem (measured on the medium's bench runs 5
and 9, grasped at 0.745 and 0.788: the right finger pressed 32 N on the stem and held the arm 2 cm
off its last waypoint, 5 cm past the demonstration's end). ``back_off`` draws the tool point back
along the tool's axis, as the gripper would withdraw, until its fingers are clear of the stem.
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
    q = _nearest_on(x, a, b)
    d = x - q
    dist = float(np.linalg.norm(d))
    if dist >= clearance_m:
        return x
    if dist < 1e-9:
        ab = b - a
        n = np.array([ab[1], -ab[0]]) if np.linalg.norm(ab) > 1e-12 else np.array([0.0, -1.0])
        d = n if n[1] < 0 or (n[1] == 0 and n[0] < 0) else -n
        dist = float(np.linalg.norm(d))
    return q + d * (clearance_m / dist)


def _nearest_on(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = float(np.clip(np.dot(x - a, ab) / max(float(np.dot(ab, ab)), 1e-18), 0.0, 1.0))
    return a + t * ab


def segments_distance(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Distance between the 2-D segments ``p``-``q`` and ``a``-``b`` (0 where they cross)."""
    def cross(o, u, v):
        return float((u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0]))

    d1, d2, d3, d4 = cross(a, b, p), cross(a, b, q), cross(p, q, a), cross(p, q, b)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return 0.0
    return min(float(np.linalg.norm(p - _nearest_on(p, a, b))), float(np.linalg.norm(q - _nearest_on(q, a, b))),
               float(np.linalg.norm(a - _nearest_on(a, p, q))), float(np.linalg.norm(b - _nearest_on(b, p, q))))


def clear_of_arm(x: np.ndarray, a: np.ndarray, b: np.ndarray, clearance_m: float, near: np.ndarray,
                 far: np.ndarray, side: int = 0, step_m: float = 0.001, most_m: float = 0.4) -> tuple[np.ndarray, int]:
    """``x`` (2,), the tool point, moved so that the palm - the segment from ``x + near`` to
    ``x + far`` (behind the tool point, in the walk's plane) - stays ``clearance_m`` from the arm
    ``a``-``b``: straight down (-z) if the tool point is under the arm's line, up if over it, by the
    least that clears (to ``step_m``). ``side`` (-1 under, +1 over) keeps the side the last
    waypoint was moved to: a path pushed under the arm stays under it round the tip (just left of
    the tip, at its height, the line alone flips the side and the next waypoint would jump 10 cm
    up). Returns the point and the side it was moved to (0: it was clear, unchanged)."""
    x, a, b, near, far = (np.asarray(v, float) for v in (x, a, b, near, far))
    if clearance_m <= 0 or segments_distance(x + near, x + far, a, b) >= clearance_m:
        return x, 0
    if side == 0:
        ab = b - a
        side = 1 if abs(ab[0]) > 1e-12 and x[1] > a[1] + ab[1] * (x[0] - a[0]) / ab[0] else -1
    return _moved_clear(x, a, b, clearance_m, near, far, np.array([0.0, float(side)]), step_m, most_m), side


def back_off(x: np.ndarray, a: np.ndarray, b: np.ndarray, clearance_m: float, near: np.ndarray, far: np.ndarray,
             axis: np.ndarray, step_m: float = 0.001, most_m: float = 0.4) -> np.ndarray:
    """``x`` (2,), the tool point, drawn back against the tool's ``axis`` (unit, in the walk's
    plane) by the least that keeps the fingers - the segment from ``x + near`` to ``x + far`` -
    ``clearance_m`` from the segment ``a``-``b`` (the hook's stem); unchanged if they already are.
    The fingers must come at the stem from behind, as the carry back does: a tool point already past
    it would be drawn back through it."""
    x, a, b, near, far, axis = (np.asarray(v, float) for v in (x, a, b, near, far, axis))
    if clearance_m <= 0 or segments_distance(x + near, x + far, a, b) >= clearance_m:
        return x
    return _moved_clear(x, a, b, clearance_m, near, far, -axis / np.linalg.norm(axis), step_m, most_m)


def _moved_clear(x: np.ndarray, a: np.ndarray, b: np.ndarray, clearance_m: float, near: np.ndarray, far: np.ndarray,
                 direction: np.ndarray, step_m: float, most_m: float) -> np.ndarray:
    """``x`` moved along ``direction`` (unit) by the least whole number of ``step_m`` that puts
    ``x + near``-``x + far`` ``clearance_m`` from ``a``-``b``, or by ``most_m``.

    The distance between a segment translated by ``t * direction`` and a fixed one is the distance
    from the point ``t * direction`` to a convex set (their Minkowski difference), so it is convex
    in ``t``: the steps that are still too near form one run from 0, and a bisection over the step
    count finds its end (about 9 distance checks where stepping took up to 400)."""
    def clear(k: int) -> bool:
        y = x + direction * (k * step_m)
        return segments_distance(y + near, y + far, a, b) >= clearance_m

    lo, hi = 0, int(most_m / step_m)  # not clear at lo (the caller checked); hi: the last step allowed
    if hi < 1 or not clear(hi):
        return x + direction * most_m
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if clear(mid) else (mid, hi)
    return x + direction * (hi * step_m)
