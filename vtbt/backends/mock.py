"""Lockstep virtual time with no physics: for tree logic, dry runs and skill plumbing tests."""

from __future__ import annotations

from .base import Backend, register_backend


@register_backend("mock")
class MockBackend(Backend):
    def __init__(self, **_: object) -> None:
        super().__init__()

    def start(self, seed: int | None) -> None:
        self.clock.t = 0.0

    def advance(self, dt_s: float) -> None:
        self.clock.t += dt_s
