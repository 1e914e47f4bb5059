"""Pixels <-> world points with a pinhole camera (``K`` intrinsics, ``X_WC`` the optical frame in
world: z forward), as every RGB-D part's frame carries them."""

from __future__ import annotations

import numpy as np


def backproject(mask: np.ndarray, depth_m: np.ndarray, K: np.ndarray, X_WC: np.ndarray,
                max_depth_m: float = 5.0) -> np.ndarray:
    """World points (N x 3) of a mask's pixels with valid depth."""
    v, u = np.nonzero(mask)
    z = depth_m[v, u].astype(float)
    ok = (z > 0.05) & (z < max_depth_m)
    u, v, z = u[ok], v[ok], z[ok]
    x = (u - K[0, 2]) / K[0, 0] * z
    y = (v - K[1, 2]) / K[1, 1] * z
    pc = np.stack([x, y, z], axis=1)
    return pc @ X_WC[:3, :3].T + X_WC[:3, 3]


def project(P_W: np.ndarray, K: np.ndarray, X_WC: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixels (N x 2, u v) and optical depths (N) of world points."""
    P = np.atleast_2d(P_W)
    pc = (P - X_WC[:3, 3]) @ X_WC[:3, :3]
    z = pc[:, 2]
    uv = (pc @ K.T)[:, :2] / np.maximum(z[:, None], 1e-9)
    return uv, z
