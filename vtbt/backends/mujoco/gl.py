"""Offscreen rendering setup shared by every MuJoCo camera.

On these CPU machines ``MUJOCO_GL=egl`` renders through Mesa's llvmpipe, which loads its own
LLVM. torch's CUDA wheels bring triton, which loads another LLVM the first time torch's optimizers
or compiler import it; if llvmpipe came first, that import crashes the process (seen: a
segmentation fault in ``triton/knobs.py`` after a MuJoCo render). Loading triton before the first
GL context avoids it, so renderers are made through :func:`renderer`.
"""

from __future__ import annotations

import importlib.util
import os

import mujoco

_ready = False


def _preload_triton() -> None:
    global _ready
    if _ready:
        return
    _ready = True
    if os.environ.get("VTBT_NO_TRITON_PRELOAD"):
        return
    if importlib.util.find_spec("triton") is not None:
        try:
            import triton  # noqa: F401
        except Exception:  # noqa: BLE001 - a broken triton must not stop rendering
            pass


def renderer(model: mujoco.MjModel, height: int, width: int) -> mujoco.Renderer:
    """A ``mujoco.Renderer`` made after triton's LLVM is in place."""
    _preload_triton()
    return mujoco.Renderer(model, height, width)
