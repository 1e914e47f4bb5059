"""Wall-clock ticking with no robot: how a tree's timing behaves on hardware, without hardware."""

from __future__ import annotations

import time

from .base import Backend, WallClock, register_backend


@register_backend("wall")
class WallBackend(Backend):
    lockstep = False

    def __init__(self, **_: object) -> None:
        super().__init__()
        self.clock = WallClock()
        self._next = 0.0

    def start(self, seed: int | None) -> None:
        self.clock = WallClock()
        self._next = 0.0

    def advance(self, dt_s: float) -> None:
        self._next += dt_s
        delay = self._next - self.clock.now_s()
        if delay > 0:
            time.sleep(delay)
        else:  # overran the tick: skip ahead rather than burst
            self._next = self.clock.now_s()
