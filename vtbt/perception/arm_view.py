"""Whether a camera still sees the free hanger arm bare, or cloth over it (RGB-D, known hanger pose).

The hanger is held by the other hand, so its pose is known (T-shirt paper, Sec. III-B) and so are
the free arm's pixels in a fixed camera. Where the arm went inside the shirt, the shirt's front
panel lies over it: those pixels change colour from what they showed while the arm was bare (a
frame taken before the enclosing is the reference: no colour model of hanger or shirt is needed).
Depth only rules pixels out: where something far nearer than a shirt on the arm appears (the
robot), they are not judged. A shirt lying wholly in front of the arm also hides it: this check
cannot tell that from "inside"; it catches the arm left bare.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .pinhole import project


@dataclass(frozen=True)
class ArmView:
    covered: float  # fraction of the judged points with cloth over the arm
    judged: int  # points in the image and not hidden by something far nearer than the arm
    changes: tuple[float, ...]  # per judged point: mean absolute colour change from the reference (0-255)


def arm_pixels(K: np.ndarray, X_WC: np.ndarray, root: np.ndarray, tip: np.ndarray, samples: tuple[float, ...],
               shape: tuple[int, int], window_px: int) -> list[tuple[int, int, float]]:
    """(column, row, depth) of the arm's sample points that project into the image."""
    root, tip = np.asarray(root, float), np.asarray(tip, float)
    uv, z = project(root + np.asarray(samples, float)[:, None] * (tip - root), np.asarray(K), np.asarray(X_WC))
    h, w = shape
    out = []
    for (u, v), d in zip(np.round(uv).astype(int), z):
        if d > 0 and window_px <= u < w - window_px and window_px <= v < h - window_px:
            out.append((int(u), int(v), float(d)))
    return out


def arm_view(rgb: np.ndarray, depth_m: np.ndarray, reference_rgb: np.ndarray, K: np.ndarray, X_WC: np.ndarray,
             root: np.ndarray, tip: np.ndarray, samples: tuple[float, ...] = (0.7, 0.8, 0.9, 0.95),
             colour_tol: float = 25.0, near_m: float = 0.06, window_px: int = 1) -> ArmView:
    """Points of the arm from ``root`` to ``tip`` (world, m; the defaults sample its outer part,
    where a hung shirt's shoulder lies over it, not the collar's opening near the centre) are
    covered where the colour in a small window changed by more than ``colour_tol`` since
    ``reference_rgb``; a point whose depth is ``near_m`` nearer than the arm is not judged."""
    changes = []
    r = window_px
    for u, v, z in arm_pixels(K, X_WC, root, tip, samples, depth_m.shape, r):
        d = depth_m[v - r: v + r + 1, u - r: u + r + 1]
        d = d[np.isfinite(d) & (d > 0)]
        if d.size and np.median(d) < z - near_m:
            continue  # something else is between the camera and the arm
        now = rgb[v - r: v + r + 1, u - r: u + r + 1].astype(float)
        then = reference_rgb[v - r: v + r + 1, u - r: u + r + 1].astype(float)
        changes.append(float(np.abs(now - then).mean()))
    covered = sum(c > colour_tol for c in changes) / len(changes) if changes else 0.0
    return ArmView(covered, len(changes), tuple(round(c, 1) for c in changes))
