"""Replay a recording through the same sensor interfaces: perception without a simulator.

``vtbt run TREE --backend replay --recording DIR`` (or ``ReplayBackend(recording=DIR)``) ticks the
tree on the recording's clock; each sensor part returns the last frame recorded at or before now,
exactly as the live sensor returned it. Arms and grippers report their recorded state; commands to
them are refused (a recording cannot move), so a tree mixing perception and motion fails clearly.
"""

from __future__ import annotations

import bisect
import json
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from ..errors import VtbtError
from ..robot.messages import ArmState, CameraFrame, GripperState, MotionStatus, TactileFrame, TouchArray
from ..robot.robot import Robot
from .base import Backend, register_backend


def _lines(path: Path) -> list[dict[str, Any]]:
    out = []
    if not path.is_file():
        return out
    lines = path.read_text(encoding="utf-8").splitlines()
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError:
            if i == len(lines) - 1:  # a run killed mid-line: the rest is intact
                break
            raise VtbtError(f"{path}:{i + 1}: not a JSON line") from None
    return out


def _png(path: Path) -> np.ndarray:
    img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise VtbtError(f"cannot read {path}")
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB) if img.ndim == 3 else img


class _Stream:
    def __init__(self, clock: Any, folder: Path):
        self.clock = clock
        self.folder = folder
        self.index = _lines(folder / "index.jsonl")
        self.stamps = [r["t"] for r in self.index]
        self._cache: tuple[int, Any] | None = None

    def record(self) -> tuple[int, dict[str, Any]]:
        i = bisect.bisect_right(self.stamps, self.clock.now_s() + 1e-9) - 1
        if i < 0:
            raise VtbtError(f"{self.folder.name}: no frame recorded before t = {self.clock.now_s():.3f} s")
        return i, self.index[i]

    def cached(self, build: Any) -> Any:
        i, rec = self.record()
        if self._cache is None or self._cache[0] != i:
            self._cache = (i, build(rec))
        return self._cache[1]


class ReplayCamera:
    def __init__(self, name: str, stream: _Stream):
        self.name, self.stream = name, stream
        first = _png(stream.folder / stream.index[0]["rgb"]) if stream.index else np.zeros((1, 1, 3), np.uint8)
        self.height, self.width = first.shape[:2]

    def capture(self, depth: bool = True, segmentation: bool = False) -> CameraFrame:
        def build(r: dict[str, Any]) -> CameraFrame:
            f = self.stream.folder
            d = np.load(f / r["depth_m"])["a"] if "depth_m" in r else None
            seg = _png(f / r["segmentation"]).astype(np.int32) - 1 if "segmentation" in r else None
            objects = {int(k): v for k, v in r.get("objects", {}).items()}
            return CameraFrame(r["t"], _png(f / r["rgb"]), d, np.array(r["K"]), np.array(r["X_WC"]), seg, objects)

        return self.stream.cached(build)


class ReplayTactile:
    def __init__(self, name: str, stream: _Stream):
        self.name, self.stream = name, stream

    def read(self) -> TactileFrame:
        def build(r: dict[str, Any]) -> TactileFrame:
            return TactileFrame(r["t"], _png(self.stream.folder / r["image"]), np.array(r["markers_px"], np.float32),
                                np.array(r["marker_disp_px"], np.float32), float(r["normal_force_n"]),
                                np.array(r["shear_force_n"]), bool(r["contact"]))

        return self.stream.cached(build)


class ReplayTouch:
    def __init__(self, name: str, stream: _Stream):
        self.name, self.stream = name, stream

    def read(self) -> TouchArray:
        return self.stream.cached(lambda r: TouchArray(r["t"], np.array(r["touched"], bool), np.array(r["force_n"]),
                                                       tuple(r["names"])))


class _ReplayMover:
    """Recorded state of an arm or gripper; every command is refused."""

    def __init__(self, name: str, backend: "ReplayBackend"):
        self.name, self.backend = name, backend

    def _refuse(self, *a: Any, **k: Any) -> MotionStatus:
        raise VtbtError(f"'{self.name}' is replayed from a recording: it cannot be commanded")

    move_joints = move_linear = impedance = stream = open = close_to = grasp = _refuse

    def stop(self, *a: Any, **k: Any) -> None:
        """Nothing moves in a replay."""


class ReplayArm(_ReplayMover):
    home = None
    kinematics = None

    def state(self) -> ArmState:
        s = self.backend.state_at()[self.name]
        return ArmState(**{k: (np.array(v) if isinstance(v, list) else v) for k, v in s.items()})

    def fk(self, q: Any = None) -> np.ndarray:
        return self.state().X_WT

    def jacobian(self, q: Any = None) -> np.ndarray:
        raise VtbtError("a replayed arm has no kinematic model")

    ik = jacobian

    def wrench(self) -> np.ndarray:
        return self.state().F_T


class ReplayGripper(_ReplayMover):
    max_width_m = 0.0

    def state(self) -> GripperState:
        return GripperState(**self.backend.state_at()[self.name])


@register_backend("replay")
class ReplayBackend(Backend):
    """Args: recording: a folder written by ``vtbt run --record``."""

    def __init__(self, recording: str | None = None, **_: Any) -> None:
        super().__init__()
        if recording is None:
            raise VtbtError("the replay backend needs --recording DIR (a folder written by 'vtbt run --record')")
        root = Path(recording)
        meta_path = root / "meta.json"
        if not meta_path.is_file():
            raise VtbtError(f"{recording}: not a recording (no meta.json)")
        self.meta = json.loads(meta_path.read_text(encoding="utf-8"))
        self.root = root
        self.states = _lines(root / "state.jsonl")
        self.state_t = [s["t"] for s in self.states]
        parts: dict[str, Any] = {}
        for name, kind in self.meta.get("parts", {}).items():
            folder = root / "streams" / name
            if kind == "camera":
                parts[name] = ReplayCamera(name, _Stream(self.clock, folder))
            elif kind == "tactile":
                parts[name] = ReplayTactile(name, _Stream(self.clock, folder))
            elif kind == "touch":
                parts[name] = ReplayTouch(name, _Stream(self.clock, folder))
            elif kind == "arm":
                parts[name] = ReplayArm(name, self)
            elif kind == "gripper":
                parts[name] = ReplayGripper(name, self)
        self.robot = Robot(self.meta.get("robot") or "replay", parts)

    def state_at(self) -> dict[str, Any]:
        i = bisect.bisect_right(self.state_t, self.clock.now_s() + 1e-9) - 1
        if i < 0:
            raise VtbtError(f"no robot state recorded before t = {self.clock.now_s():.3f} s")
        return self.states[i]["parts"]

    def start(self, seed: int | None) -> None:
        self.clock.t = 0.0

    def advance(self, dt_s: float) -> None:
        self.clock.t = round(self.clock.t + dt_s, 9)

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "lockstep": True, "recording": str(self.root)}
