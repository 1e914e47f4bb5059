"""Where a hanging garment's side edge lies at each height, from an RGB-D frame.

Algorithm 1 searches for the edge along a line at one height; how well that height is chosen
shows in how the edge moves with it: where the edge runs steeply (a side seam) a search line
raised or lowered by the paper's 2 cm (Fig. 8) grasps the same part of the shirt, where it runs
flat (a shoulder) the grasp lands centimetres further in. The cloth is told from the rest of the
view by where it is (a box about the hanger plane, which the other hand holds in a known place),
not by its colour, so the same code serves every shirt.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vtbt.robot.messages import CameraFrame

from .pinhole import backproject


@dataclass(frozen=True)
class Box:
    """An axis-aligned region of the world (m) that holds the garment and nothing else in view."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def __post_init__(self) -> None:
        if not all(a < b for a, b in zip(self.lo, self.hi)):
            raise ValueError(f"box: every lower bound must be under its upper one, got lo {self.lo} hi {self.hi}")

    def holds(self, P: np.ndarray) -> np.ndarray:
        return np.all((P > np.asarray(self.lo)) & (P < np.asarray(self.hi)), axis=1)


def frame_points(frame: CameraFrame, box: Box) -> np.ndarray:
    """World points (N x 3) of the frame's pixels that fall inside ``box``."""
    if frame.depth_m is None:
        raise ValueError("the frame has no depth: capture it with depth")
    P = backproject(np.ones(frame.depth_m.shape, bool), frame.depth_m, frame.K, frame.X_WC)
    return P[box.holds(P)]


def edge_profile(points: np.ndarray, heights: np.ndarray, band_m: float = 0.005, side: int = -1) -> np.ndarray:
    """The outermost x (``side`` -1: least, +1: greatest) of the points within ``band_m`` of each
    height (world z); NaN where no point is."""
    if side not in (-1, 1):
        raise ValueError(f"side must be -1 or +1, got {side}")
    points = np.asarray(points, float).reshape(-1, 3)
    out = np.full(len(heights), np.nan)
    for k, z in enumerate(np.asarray(heights, float)):
        x = points[np.abs(points[:, 2] - z) <= band_m, 0]
        if len(x):
            out[k] = x.min() if side < 0 else x.max()
    return out


def edge_point(points: np.ndarray, z: float, band_m: float = 0.01, near_m: float = 0.01, side: int = -1) -> np.ndarray | None:
    """Where the edge is at height ``z``, depth included: the outermost x of the points within
    ``band_m`` of ``z`` and the median y (world) of those within ``near_m`` of it; None where no
    point is. A hanging shirt's edge is not in the hanger plane (its drooped half hangs several
    centimetres in front of or behind it, shirt by shirt), and fingers closing across that plane
    pinch the edge only where they close round it."""
    if side not in (-1, 1):
        raise ValueError(f"side must be -1 or +1, got {side}")
    points = np.asarray(points, float).reshape(-1, 3)
    band = points[np.abs(points[:, 2] - z) <= band_m]
    if not len(band):
        return None
    x = band[:, 0].min() if side < 0 else band[:, 0].max()
    near = band[np.abs(band[:, 0] - x) <= near_m]
    return np.array([x, float(np.median(near[:, 1])), z])


def edge_drift(heights: np.ndarray, edge_x: np.ndarray, reach_m: float) -> np.ndarray:
    """How far (m) the edge moves over heights within ``reach_m`` of each height (max - min, NaN
    where the profile has a gap there or does not reach that far): what a search line moved by up
    to ``reach_m`` changes."""
    heights, edge_x = np.asarray(heights, float), np.asarray(edge_x, float)
    out = np.full(len(heights), np.nan)
    for k, z in enumerate(heights):
        if z - reach_m < heights.min() - 1e-9 or z + reach_m > heights.max() + 1e-9:
            continue
        near = edge_x[np.abs(heights - z) <= reach_m + 1e-9]
        if len(near) and not np.isnan(near).any():
            out[k] = near.max() - near.min()
    return out
