"""A run's blackboard as files (``vtbt run --outputs F.json``).

Everything JSON holds goes into ``F.json``; an array too big to read as text (a camera frame's
image, a mask) goes into ``F.npz`` beside it, and the JSON names it there, so nothing the tree
wrote is lost as a truncated repr. Both are written whole to temporary names first: a failed
write leaves the previous files, never half of one.
"""

from __future__ import annotations

import dataclasses
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from .recorder import write_atomic

BIG = 256  # arrays with more elements than this go to the .npz


def to_plain(outputs: dict[str, Any], npz_name: str) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """(JSON-ready values, big arrays by their dotted blackboard path)."""
    arrays: dict[str, np.ndarray] = {}

    def plain(v: Any, where: str) -> Any:
        if isinstance(v, np.ndarray):
            if v.size <= BIG:
                return v.tolist()
            arrays[where] = v
            return {"npz": npz_name, "key": where, "shape": list(v.shape), "dtype": str(v.dtype)}
        if isinstance(v, np.generic):
            return v.item()
        if dataclasses.is_dataclass(v) and not isinstance(v, type):
            return {"type": type(v).__name__,
                    **{f.name: plain(getattr(v, f.name), f"{where}.{f.name}") for f in dataclasses.fields(v)}}
        if isinstance(v, dict):
            return {str(k): plain(x, f"{where}.{k}") for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [plain(x, f"{where}.{i}") for i, x in enumerate(v)]
        if v is None or isinstance(v, (bool, int, float, str)):
            return v
        return repr(v)

    return {k: plain(v, k) for k, v in outputs.items()}, arrays


def write_outputs(path: str | os.PathLike[str], outputs: dict[str, Any]) -> list[Path]:
    """Write ``path`` (JSON) and, if any array is big, ``path`` with suffix .npz; returns what was written."""
    path = Path(path)
    npz = path.with_suffix(".npz")
    values, arrays = to_plain(outputs, npz.name)
    text = json.dumps(values)
    if arrays:
        def save(tmp: Path) -> None:
            with open(tmp, "wb") as f:
                np.savez_compressed(f, **arrays)

        write_atomic(npz, save)
    write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))
    return [path, npz] if arrays else [path]
