"""What a skill declares in one place: typed ports (blackboard wiring) and typed, ranged params.

Ports carry data between nodes through blackboard keys (``"{grasp_point}"`` in YAML, the
BehaviorTree.CPP meaning). Params configure a node and are fixed when the tree loads.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from .types import get_type


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()
"""Default of a param or port that the tree must set."""


@dataclass(frozen=True)
class Port:
    """A typed input or output of a skill or tree.

    Args:
        type: a type name from :mod:`vtbt.bt.types`.
        doc: one line for the palette (``vtbt skills``).
        default: input only; the value read when the port is left unwired. REQUIRED = must wire.
    """

    type: str
    doc: str = ""
    default: Any = REQUIRED

    def __post_init__(self) -> None:
        get_type(self.type)  # fail at import of the skill, not at load of a tree

    @property
    def required(self) -> bool:
        return self.default is REQUIRED


@dataclass(frozen=True)
class Param:
    """A typed node setting with an optional closed range or set of choices."""

    type: str
    default: Any = REQUIRED
    doc: str = ""
    range: tuple[float | None, float | None] | None = None
    choices: tuple[Any, ...] | None = None

    def __post_init__(self) -> None:
        get_type(self.type)

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def problem(self, value: Any) -> str | None:
        """Why ``value`` is not acceptable, or None."""
        t = get_type(self.type)
        if not t.check(value):
            return f"expects {self.type} ({t.doc}), got {type(value).__name__} {value!r}"
        if self.range is not None:
            lo, hi = self.range
            if (lo is not None and value < lo) or (hi is not None and value > hi):
                return f"{value!r} is outside the range [{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}]"
        if self.choices is not None and value not in self.choices:
            return f"{value!r} is not one of {', '.join(map(repr, self.choices))}"
        return None

    def describe(self) -> str:
        bits = [self.type]
        bits.append("required" if self.required else f"default {self.default!r}")
        if self.range:
            bits.append(f"range [{self.range[0]}, {self.range[1]}]")
        if self.choices:
            bits.append("one of " + "|".join(map(str, self.choices)))
        return ", ".join(bits)


_REF = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_]*(?:/[A-Za-z_][A-Za-z0-9_]*)*)\}$")


def parse_ref(value: Any) -> str | None:
    """``"{key}"`` -> ``"key"``; anything else -> None (a literal value)."""
    if isinstance(value, str):
        m = _REF.match(value.strip())
        if m:
            return m.group(1)
    return None


@dataclass(frozen=True)
class Literal:
    """An input bound to a constant instead of a blackboard key."""

    value: Any
