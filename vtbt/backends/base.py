"""The backend seam: what the runner needs from a simulator or a real robot.

A backend owns the clock. In simulation the clock is lockstep: ``advance(dt)`` steps physics
by exactly ``dt`` so a run is reproducible under a seed. On hardware ``advance`` sleeps until
the next tick deadline of the wall clock while the control loop runs on its own.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from typing import Any, Callable

from ..errors import VtbtError


class SimClock:
    """Simulated seconds, advanced only by the backend."""

    def __init__(self) -> None:
        self.t = 0.0

    def now_s(self) -> float:
        return self.t


class WallClock:
    """Monotonic wall seconds since the backend started."""

    def __init__(self) -> None:
        self.t0 = time.monotonic()

    def now_s(self) -> float:
        return time.monotonic() - self.t0


class Backend(ABC):
    """start -> (tick, advance)* -> stop_motion -> close."""

    name = ""
    lockstep = True  # simulated time: a tick takes no wall time on the robot's clock

    def __init__(self) -> None:
        self.clock: Any = SimClock()
        self.robot: Any = None  # robot parts (interfaces) for skills; filled by robot backends

    @abstractmethod
    def start(self, seed: int | None) -> None:
        """Bring the robot (or simulation) to its initial state; deterministic under ``seed``."""

    @abstractmethod
    def advance(self, dt_s: float) -> None:
        """Let ``dt_s`` of robot-clock time pass (step physics, or wait for the next deadline)."""

    def stop_motion(self) -> None:
        """Halt: every part holds still. Called once when a run ends or is interrupted."""

    def close(self) -> None:
        """Release the simulator or the device connections."""

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "lockstep": self.lockstep}


_BACKENDS: dict[str, Callable[..., Backend]] = {}


def register_backend(name: str) -> Callable[[type[Backend]], type[Backend]]:
    def deco(cls: type[Backend]) -> type[Backend]:
        cls.name = name
        _BACKENDS[name] = cls
        return cls

    return deco


def make_backend(name: str, **options: Any) -> Backend:
    _load_builtin()
    try:
        factory = _BACKENDS[name]
    except KeyError:
        raise VtbtError(f"unknown backend {name!r} (available: {', '.join(sorted(_BACKENDS))})") from None
    return factory(**options)


def _load_builtin() -> None:
    from . import mock, replay, wall  # noqa: F401
    from .mujoco import backend  # noqa: F401
