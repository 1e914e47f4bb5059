"""Signals skills derive from an optical tactile image, the same for a simulated or a real sensor.

- :func:`ssim`: structural similarity (Wang et al. 2004, 11x11 Gaussian window, sigma 1.5) of two
  images; the T-shirt paper's Algorithm 1 thresholds it to tell cloth from no cloth.
- :func:`contact_mask`: where the image departs from the unloaded pad.
- :func:`edge_pose`: offset and angle of a cloth edge crossing the pad (the dressing paper's
  tactile edge-pose cost), from the boundary of the contact region inside the pad.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


def _gray(img: np.ndarray) -> np.ndarray:
    if img.ndim == 3:
        img = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY)
    return img.astype(np.float32)


def ssim(a: np.ndarray, b: np.ndarray) -> float:
    """Mean SSIM of two images (RGB or gray, 8-bit range)."""
    x, y = _gray(a), _gray(b)
    if x.shape != y.shape:
        raise ValueError(f"images differ in size: {x.shape} vs {y.shape}")
    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    blur = lambda z: cv2.GaussianBlur(z, (11, 11), 1.5)  # noqa: E731
    mx, my = blur(x), blur(y)
    sxx = blur(x * x) - mx * mx
    syy = blur(y * y) - my * my
    sxy = blur(x * y) - mx * my
    s = ((2 * mx * my + c1) * (2 * sxy + c2)) / ((mx * mx + my * my + c1) * (sxx + syy + c2))
    return float(s.mean())


def contact_mask(image: np.ndarray, reference: np.ndarray, threshold: float = 12.0) -> np.ndarray:
    """Pixels whose colour departs from the unloaded pad by more than ``threshold`` (8-bit levels)."""
    diff = np.abs(image.astype(np.int16) - reference.astype(np.int16)).max(axis=2 if image.ndim == 3 else None)
    diff = cv2.GaussianBlur(diff.astype(np.float32), (0, 0), 3.0)
    mask = (diff > threshold).astype(np.uint8)
    mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, np.ones((9, 9), np.uint8))
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((5, 5), np.uint8))
    return mask.astype(bool)


@dataclass(frozen=True)
class EdgePose:
    """A straight edge crossing the pad, as a cloth edge lies when it enters between the fingers.

    ``offset_m``: signed distance of the edge from the pad centre along the image's u axis (the
    finger's length, + toward the fingertip); ``angle_rad``: the edge's angle to the image's v axis
    (across the finger), in (-pi/2, pi/2]; ``covered``: +1 if the material lies on the +u side.
    """

    found: bool
    offset_m: float = 0.0
    angle_rad: float = 0.0
    covered: int = 0
    contact_fraction: float = 0.0


def edge_pose(mask: np.ndarray, m_per_px: float, border_px: int = 6, min_points: int = 30) -> EdgePose:
    """Fit the boundary of the contact region that lies inside the pad (not on its rim)."""
    h, w = mask.shape
    frac = float(mask.mean())
    if frac < 0.02 or frac > 0.98:
        return EdgePose(False, contact_fraction=frac)
    m8 = mask.astype(np.uint8)
    edges = cv2.morphologyEx(m8, cv2.MORPH_GRADIENT, np.ones((3, 3), np.uint8)) > 0
    edges[:border_px, :] = edges[-border_px:, :] = False
    edges[:, :border_px] = edges[:, -border_px:] = False
    vs, us = np.nonzero(edges)
    if len(us) < min_points:
        return EdgePose(False, contact_fraction=frac)
    pts = np.stack([us, vs], axis=1).astype(np.float32)
    du, dv, u0, v0 = cv2.fitLine(pts, cv2.DIST_HUBER, 0, 0.01, 0.01).ravel()
    if dv < 0:
        du, dv = -du, -dv
    angle = float(np.arctan2(du, dv))  # 0 when the edge runs along v
    if angle > np.pi / 2:
        angle -= np.pi
    elif angle <= -np.pi / 2:
        angle += np.pi
    nu, nv = np.cos(angle), -np.sin(angle)  # unit normal, +u for an edge along v
    cu, cv = (w - 1) / 2, (h - 1) / 2
    offset_px = float((u0 - cu) * nu + (v0 - cv) * nv)
    vv, uu = np.nonzero(mask)
    side = int(np.sign(np.mean((uu - u0) * nu + (vv - v0) * nv)))
    return EdgePose(True, offset_px * m_per_px, angle, side, frac)
