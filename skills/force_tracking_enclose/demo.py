"""The demonstration (T-shirt paper, Sec. IV-A): a trajectory in the hanger plane relative to the
grasp point, sampled every 1 cm, and the shear measured at each waypoint.

Two forms on disk:
- a *path* (YAML): ``waypoints_m: [[dx, dz], ...]`` - the polyline a person would guide the arm
  along (the paper teaches it in admittance mode); resampled at ``step_m`` (1 cm), no forces yet.
- a *demonstration* (``.npz`` written by ``vtbt collect tshirt-demo``): ``X_d`` (T x 2, m),
  ``F_d`` (T x 2, px), and the command, shirt and outcome that produced them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from vtbt.errors import VtbtError

ROOT = Path(__file__).resolve().parents[2]


def resolve(path: str) -> Path:
    """A file named relative to the working directory, else to the project root."""
    p = Path(path)
    for cand in (p, ROOT / p):
        if cand.is_file():
            return cand
    raise VtbtError(f"file not found: {path}")


def resample(points: np.ndarray, step_m: float = 0.01) -> np.ndarray:
    """Points every ``step_m`` along a polyline (its ends kept)."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    n = max(2, int(np.ceil(s[-1] / step_m - 1e-9)) + 1)
    t = np.linspace(0.0, s[-1], n)
    return np.stack([np.interp(t, s, points[:, k]) for k in range(points.shape[1])], axis=1)


def _yaml_doc(f: Path) -> Any:
    import yaml

    try:
        return yaml.safe_load(f.read_text())
    except yaml.YAMLError as e:
        raise VtbtError(f"{f}: not YAML: {e}") from None


def _path_of(doc: Any, f: Path) -> np.ndarray:
    """A path file's waypoints (its parsed ``doc``), resampled at its ``step_m``."""
    pts = np.asarray((doc or {}).get("waypoints_m", []), float) if isinstance(doc, dict) else np.zeros((0,))
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
        raise VtbtError(f"{f}: 'waypoints_m' must list at least two [dx, dz] points (m, relative to the grasp)")
    step = float(doc.get("step_m", 0.01))
    return resample(pts, step)


def load_path(path: str) -> np.ndarray:
    f = resolve(path)
    return _path_of(_yaml_doc(f), f)


def read_demo(path: str) -> tuple[np.ndarray, np.ndarray, dict]:
    """(X_d, F_d, meta) from one read of a demonstration file, or (X_d, zeros, its keys) from a path
    file; meta is what the file records of how it was made (command, robot, seed, walk, x_grasp),
    empty where it records nothing."""
    f = resolve(path)
    if f.suffix in (".yaml", ".yml"):
        doc = _yaml_doc(f)
        X = _path_of(doc, f)
        return X, np.zeros_like(X), doc
    try:
        with np.load(f, allow_pickle=False) as z:
            X, F = np.asarray(z["X_d"], float), np.asarray(z["F_d"], float)
            meta = json.loads(str(z["meta"])) if "meta" in z.files else {}
    except (OSError, ValueError, KeyError) as e:
        raise VtbtError(f"{f}: not a demonstration file (needs arrays X_d, F_d; meta JSON if any): {e}") from None
    if X.ndim != 2 or X.shape[1] != 2 or F.shape != X.shape or len(X) < 2:
        raise VtbtError(f"{f}: X_d and F_d must both be T x 2 with T >= 2 (got {X.shape}, {F.shape})")
    return X, F, meta if isinstance(meta, dict) else {}


def load_demo(path: str) -> tuple[np.ndarray, np.ndarray]:
    """(X_d, F_d) from a demonstration file, or (X_d, zeros) from a path file."""
    X, F, _ = read_demo(path)
    return X, F


def demo_meta(path: str) -> dict:
    """What a demonstration file records of how it was made (see :func:`read_demo`)."""
    return read_demo(path)[2]


SHEAR_SOURCES = ("markers", "sensor")  # force_tracking_enclose's shear_from: mean marker px, or the pad's N


def shear_unit(source: str) -> str:
    """px for the mean marker displacement, N for the pad's own shear estimate."""
    return "N" if source == "sensor" else "px"


def shear_source(meta: dict) -> str:
    """The shear a demonstration or dataset was read with (its ``meta``'s walk; made before the choice: markers)."""
    walk = meta.get("walk", {})
    return str(walk.get("shear_from", "markers")) if isinstance(walk, dict) else "markers"


def demo_grasp(path: str, meta: dict | None = None) -> np.ndarray | None:
    """Where the demonstration's shirt was grasped (world x, z; m), as its file records it (a path
    file may say so with ``x_grasp: [x, y, z]``); None where it does not. ``meta``: the file's, if
    already read."""
    g = (demo_meta(path) if meta is None else meta).get("x_grasp")
    if g is None:
        return None
    g = np.asarray(g, float)
    if g.shape != (3,):
        raise VtbtError(f"{resolve(path)}: x_grasp must be [x, y, z] (m), got {g.tolist()}")
    return g[[0, 2]]


def anchored(X: np.ndarray, gap: np.ndarray, over_m: float) -> np.ndarray:
    """The path from a grasp ``gap`` (world x, z; m) short of where it would have to be to walk the
    demonstration's path where that ran: it starts at this grasp and makes the gap up linearly in
    path length over its first ``over_m``, then runs ``gap`` beside the path relative to this grasp.
    The hanger does not move with the grasp: a search line moved up or down (the paper's Fig. 8)
    would otherwise carry the whole path past the free tip that much lower."""
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(X, axis=0), axis=1))])
    ramp = np.clip(s / over_m, 0.0, 1.0) if over_m > 0 else np.ones_like(s)
    return X + ramp[:, None] * np.asarray(gap, float)[None, :]
