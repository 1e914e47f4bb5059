"""A robot as skills see it: named parts, each satisfying one interface of ``interfaces.py``."""

from __future__ import annotations

from typing import Any, TypeVar

from ..errors import VtbtError

P = TypeVar("P")


class Robot:
    def __init__(self, name: str, parts: dict[str, Any]):
        self.name = name
        self.parts = parts

    def part(self, name: str, kind: type[P]) -> P:
        """The part called ``name``, checked to be a ``kind`` (Arm, Gripper, Camera...)."""
        p = self.parts.get(name)
        if p is None:
            raise VtbtError(f"robot '{self.name}' has no part '{name}' (parts: {', '.join(sorted(self.parts)) or 'none'})")
        if not isinstance(p, kind):
            raise VtbtError(f"part '{name}' of robot '{self.name}' is not a {kind.__name__}")
        return p

    def stop(self) -> None:
        """Every part that moves holds still."""
        for p in self.parts.values():
            stop = getattr(p, "stop", None)
            if stop is not None:
                stop()
