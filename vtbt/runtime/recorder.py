"""Recording a run: every sensor stream, robot state, command and the tree's event log.

The format is a folder of plain files anyone can load with ``json``, ``numpy`` and an image
reader, no vtbt needed::

    DIR/meta.json                  what was run: tree, robot, backend, parts and their kinds
    DIR/events.jsonl               the tree's event log (``vtbt log DIR``)
    DIR/state.jsonl                one line per tick: time and every arm's / gripper's state
    DIR/commands.jsonl             every command sent to a part, with its time
    DIR/streams/<part>/index.jsonl one line per frame: its stamp, its files, its scalar values
    DIR/streams/<part>/000042.png  images (PNG, lossless); depth as float32 .npz (metres, exact);
                                   segmentation as 16-bit PNG of object id + 1

Why not one container file (HDF5, MCAP): a crash must never corrupt what was already written.
Here every data file is written whole to a temporary name and renamed into place before its
index line is appended and flushed, so a killed run leaves complete files and at most one
truncated last JSON line, which readers skip (:func:`vtbt.runtime.runner.read_log` does).
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import IO, Any

import cv2
import numpy as np

from ..robot.messages import CameraFrame, TactileFrame, TouchArray

FORMAT = "vtbt-recording/1"


def _json(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return v.item()
    return v


def write_atomic(path: Path, write: Any) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    write(tmp)
    os.replace(tmp, path)


def save_png(path: Path, rgb: np.ndarray) -> None:
    def w(tmp: Path) -> None:
        ok, buf = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR) if rgb.ndim == 3 else rgb)
        if not ok:
            raise OSError(f"cannot encode {path}")
        tmp.write_bytes(buf.tobytes())

    write_atomic(path, w)


def save_npz(path: Path, arr: np.ndarray) -> None:
    """An array, exact and zlib-compressed (``np.load(path)["a"]``)."""

    def w(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.savez_compressed(f, a=arr)

    write_atomic(path, w)


def part_kind(part: Any) -> str:
    from ..robot.interfaces import Arm, Camera, Gripper, TactileSensor, TouchSensor

    for kind, proto in (("arm", Arm), ("gripper", Gripper), ("camera", Camera), ("tactile", TactileSensor),
                        ("touch", TouchSensor)):
        if isinstance(part, proto):
            return kind
    return "other"


class Recorder:
    """Polls every part after each tick and writes what is new."""

    def __init__(self, root: str, robot: Any, meta: dict[str, Any]):
        self.root = Path(root)
        (self.root / "streams").mkdir(parents=True, exist_ok=True)
        self.robot = robot
        self.kinds = {name: part_kind(p) for name, p in (robot.parts.items() if robot else [])}
        write_atomic(self.root / "meta.json", lambda t: t.write_text(json.dumps(
            {"format": FORMAT, "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "parts": self.kinds, **meta}, indent=1)))
        self.state: IO[str] = open(self.root / "state.jsonl", "w", encoding="utf-8")
        self.commands: IO[str] = open(self.root / "commands.jsonl", "w", encoding="utf-8")
        self.index: dict[str, IO[str]] = {}
        self.last: dict[str, float] = {}
        self.count: dict[str, int] = {}
        for name, kind in self.kinds.items():
            if kind in ("camera", "tactile", "touch"):
                d = self.root / "streams" / name
                d.mkdir(parents=True, exist_ok=True)
                self.index[name] = open(d / "index.jsonl", "w", encoding="utf-8")
                self.count[name] = 0

    def command(self, t: float, part: str, command: str, args: dict[str, Any]) -> None:
        self.commands.write(json.dumps({"t": round(t, 6), "part": part, "command": command,
                                        "args": {k: _json(v) for k, v in args.items()}}) + "\n")

    def tick(self, t: float) -> None:
        parts = {}
        for name, kind in self.kinds.items():
            p = self.robot.parts[name]
            if kind in ("arm", "gripper"):
                parts[name] = {k: _json(v) for k, v in p.state().__dict__.items()}
            elif kind == "camera":
                self._frame(name, p.capture(depth=True, segmentation=True))
            elif kind in ("tactile", "touch"):
                self._frame(name, p.read())
        if parts:
            self.state.write(json.dumps({"t": round(t, 6), "parts": parts}) + "\n")
        self.state.flush()
        self.commands.flush()

    def _frame(self, name: str, f: Any) -> None:
        if self.last.get(name) == f.stamp_s:
            return  # nothing new at this sensor's rate
        self.last[name] = f.stamp_s
        i = self.count[name] = self.count[name] + 1
        d = self.root / "streams" / name
        rec: dict[str, Any] = {"t": f.stamp_s}
        if isinstance(f, CameraFrame):
            save_png(d / f"{i:06d}.png", f.rgb)
            rec.update(rgb=f"{i:06d}.png", K=_json(f.K), X_WC=_json(f.X_WC))
            if f.depth_m is not None:
                save_npz(d / f"{i:06d}_depth.npz", f.depth_m)
                rec["depth_m"] = f"{i:06d}_depth.npz"
            if f.segmentation is not None:  # ids + 1 as 16-bit PNG: 0 = nothing
                save_png(d / f"{i:06d}_seg.png", (f.segmentation + 1).astype(np.uint16))
                rec["segmentation"] = f"{i:06d}_seg.png"
                rec["objects"] = {str(k): v for k, v in f.objects.items()}
        elif isinstance(f, TactileFrame):
            save_png(d / f"{i:06d}.png", f.image)
            rec.update(image=f"{i:06d}.png", markers_px=_json(f.markers_px), marker_disp_px=_json(f.marker_disp_px),
                       normal_force_n=f.normal_force_n, shear_force_n=_json(f.shear_force_n), contact=bool(f.contact))
        elif isinstance(f, TouchArray):
            rec.update(touched=_json(f.touched), force_n=_json(f.force_n), names=list(f.names))
        self.index[name].write(json.dumps(rec) + "\n")
        self.index[name].flush()

    def close(self) -> None:
        for f in (self.state, self.commands, *self.index.values()):
            f.close()


__all__ = ["FORMAT", "Recorder"]
