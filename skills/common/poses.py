"""Building tool poses from what a tree author writes: a position, roll-pitch-yaw, an offset."""

from __future__ import annotations

import numpy as np


def rpy_matrix(rpy_deg: np.ndarray) -> np.ndarray:
    """Rotation of fixed-axis roll (x), pitch (y), yaw (z) in degrees: R = Rz Ry Rx."""
    r, p, y = np.radians(np.asarray(rpy_deg, float))
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def pose(position: np.ndarray, rpy_deg: np.ndarray, offset: np.ndarray | None = None) -> np.ndarray:
    X = np.eye(4)
    X[:3, :3] = rpy_matrix(rpy_deg)
    X[:3, 3] = np.asarray(position, float) + (0 if offset is None else np.asarray(offset, float))
    return X
