"""Whether a garment encloses a hanger arm, from the garment's mesh (T-shirt paper, Sec. IV).

Used on ground truth in simulation (a motion-capture stand-in) and on any reconstructed mesh: an
arm is *inside* the shirt where rays cast from points on the arm hit cloth in front (-y), behind
(+y) and above: the front layer, the back layer and the shoulder seam between them. A shirt that
merely lies against the arm, or hangs below it, fails one of the three.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_DIRECTIONS = {"front": (0.0, -1.0, 0.0), "back": (0.0, 1.0, 0.0), "up": (0.0, 0.0, 1.0)}


def ray_hits(origin: np.ndarray, direction: np.ndarray, vertices: np.ndarray, faces: np.ndarray,
             max_dist: float = np.inf) -> float:
    """Distance to the nearest triangle along the ray (Moller-Trumbore), ``inf`` if none."""
    a, b, c = vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]
    e1, e2 = b - a, c - a
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = np.asarray(origin, float) - a
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ d) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0) & (t <= max_dist)
    return float(t[hit].min()) if hit.any() else float("inf")


@dataclass(frozen=True)
class ArmEnclosure:
    enclosed: bool
    fraction: float  # of the sampled arm points that are inside the shirt
    hits: dict[str, float]  # per direction: the largest distance to cloth over the points (inf: missed)
    seen: dict[str, float]  # per direction: the part of the points that see cloth


def arm_enclosure(vertices: np.ndarray, faces: np.ndarray, centre: np.ndarray, tip: np.ndarray,
                  samples: tuple[float, ...] = (0.75, 0.85, 0.95), reach_m: float = 0.1,
                  need: float = 0.66) -> ArmEnclosure:
    """Sample points along the arm from ``centre`` to ``tip``; enclosed where ``need`` of them see
    cloth within ``reach_m`` in front, behind and (up, slightly front or back, past a seam) above."""
    centre, tip = np.asarray(centre, float), np.asarray(tip, float)
    inside = 0
    worst = {k: 0.0 for k in _DIRECTIONS}
    seen = {k: 0 for k in _DIRECTIONS}
    for s in samples:
        p = centre + s * (tip - centre)
        dist = {k: ray_hits(p, d, vertices, faces, reach_m) for k, d in _DIRECTIONS.items()}
        # a ray straight up can slip along a seam's fold line: try a little to each side as well
        dist["up"] = min(dist["up"], *(ray_hits(p, (0.0, sy, 1.0), vertices, faces, reach_m) for sy in (-0.25, 0.25)))
        inside += all(np.isfinite(v) for v in dist.values())
        for k, v in dist.items():
            worst[k] = max(worst[k], v)
            seen[k] += bool(np.isfinite(v))
    frac = inside / len(samples)
    return ArmEnclosure(frac >= need, frac, worst, {k: n / len(samples) for k, n in seen.items()})


def collar_pass(enclosure: ArmEnclosure, margin_m: float) -> str:
    """How the held collar passed the free arm, for telling failures apart: ``inside`` (the arm is
    in the shirt), ``short`` (the collar's end has not passed the tip), ``behind`` or ``in front``
    (all the cloth by the arm is on one side of it: the collar went past the tip on that side, not
    round it), ``under`` (cloth on both sides, none above: the collar hangs below the arm),
    ``partly`` (cloth all round too little of the arm) or ``clear`` (no cloth by the arm at all)."""
    if enclosure.enclosed:
        return "inside"
    if margin_m < 0:
        return "short"
    front, back = enclosure.seen["front"] > 0, enclosure.seen["back"] > 0
    if front and back:
        return "under" if enclosure.seen["up"] == 0 else "partly"
    return "in front" if front else "behind" if back else "clear"


def safety_margin(collar: np.ndarray, tip: np.ndarray, side: int = -1) -> float:
    """The paper's margin: how far the collar's end reaches past the hanger tip (m, along x, outward
    for the tip on ``side``); negative when the collar end is still inside the tip."""
    ends = collar[:, 0] * side
    return float(ends.max() - tip[0] * side)
