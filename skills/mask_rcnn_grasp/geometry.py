"""The grasp points the skill and the evaluation choose from segmentation masks, back-projected
with depth (``vtbt.perception.pinhole``; numpy only).

Grasp rule (Sec. IV-D, Fig. 5a-b of the dressing paper): the first hand grasps the collar *near the
hanging point*; the second hand grasps the segmented edge *next to the first hand*.

- ``collar_grasp_point``: back-project the collar mask with depth; the hanging stretch of the collar
  is the part at clip height - points within ``band_m`` of the highest collar point (the free rest
  of the collar droops below it). Its clipped end is the end where the edge that reaches highest
  meets it (the edge under the end clip hangs from the rail; the free end's edge hangs lower). The
  grasp point is the median of the collar's points ``inboard_m`` in from that end - near the
  hanging point, with room for the second hand on the edge below it - at ``below_top_m`` under the
  collar's top edge there (a 1.9 cm pad centred there lies wholly on the collar).
- ``edge_grasp_point``: back-project each edge mask; keep the edge instance whose points come
  closest to the first grasp point; on it, the points between ``drop_m`` and ``drop_m + 5 cm``
  below the first grasp point; their median.
"""

from __future__ import annotations

import numpy as np


def collar_grasp_point(points_W: np.ndarray, edges_W: list[np.ndarray] | None = None, band_m: float = 0.02,
                       inboard_m: float = 0.065, below_top_m: float = 0.0175) -> np.ndarray | None:
    """First-hand grasp point on a collar hung by clips at one end (see the module docstring)."""
    if len(points_W) < 10:
        return None
    z = points_W[:, 2]
    top = np.percentile(z, 99)  # the highest collar points, ignoring a few outliers
    band = points_W[z >= top - band_m]
    if len(band) < 5:
        return None
    y_lo, y_hi = np.percentile(band[:, 1], [1, 99])
    # the clipped end: where the edge that reaches highest meets the collar
    best = None
    for P in edges_W or []:
        if len(P) >= 10:
            e_top = np.percentile(P[:, 2], 98)
            if best is None or e_top > best[0]:
                best = (e_top, float(np.median(P[:, 1])))
    def at(sel: np.ndarray) -> np.ndarray:
        p = np.median(sel, axis=0)
        p[2] = np.percentile(sel[:, 2], 95) - below_top_m  # the collar's top edge there, minus a pad's half
        return p

    if best is None:
        return at(band)
    toward = 1.0 if abs(best[1] - y_lo) < abs(best[1] - y_hi) else -1.0  # +1: clipped end at y_lo
    y_end = y_lo if toward > 0 else y_hi
    target = y_end + toward * inboard_m
    for half in (0.012, 0.025):  # the collar there (between the clips it may sag below the band)
        sel = points_W[np.abs(points_W[:, 1] - target) < half]
        if len(sel) >= 5:
            return at(sel)
    return None


def edge_grasp_point(edges_W: list[np.ndarray], first_W: np.ndarray, drop_m: float = 0.06,
                     span_m: float = 0.05) -> np.ndarray | None:
    best, best_d = None, np.inf
    for P in edges_W:
        if len(P) < 10:
            continue
        d = np.min(np.linalg.norm(P - first_W, axis=1))
        if d < best_d:
            best, best_d = P, d
    if best is None or best_d > 0.15:
        return None
    dz = first_W[2] - best[:, 2]
    sel = best[(dz >= drop_m) & (dz <= drop_m + span_m)]
    if len(sel) < 5:
        return None
    return np.median(sel, axis=0)


def local_normal(points_W: np.ndarray, at_W: np.ndarray, radius_m: float = 0.05) -> np.ndarray | None:
    """Horizontal unit normal (x >= 0) of the cloth near ``at_W``: the least-variance direction
    of the points within ``radius_m``, with its vertical part dropped (a hanging cloth)."""
    near = points_W[np.linalg.norm(points_W - at_W, axis=1) < radius_m]
    if len(near) < 10:
        return None
    c = near - near.mean(axis=0)
    _, _, vt = np.linalg.svd(c, full_matrices=False)
    n = vt[-1].copy()
    n[2] = 0.0
    if np.linalg.norm(n) < 0.3:  # the cloth there is nearly horizontal: no side grasp from it
        return None
    n /= np.linalg.norm(n)
    return n if n[0] >= 0 else -n
