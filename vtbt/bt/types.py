"""Port and parameter value types, by name, as trees and skills spell them.

A type is a name (``float``, ``vec3``, ``pose``...) with a run-time check. Later layers add their
own (images, tactile frames) with :func:`register_type`. Wiring is checked by name at load time:
a key written as one type and read as another is a load error, before anything moves.
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Integral, Real
from typing import Any, Callable

import numpy as np


@dataclass(frozen=True)
class PortType:
    name: str
    check: Callable[[Any], bool]
    doc: str
    accepts: frozenset[str] = frozenset()  # other types whose values this one reads


_TYPES: dict[str, PortType] = {}


def register_type(name: str, check: Callable[[Any], bool], doc: str, accepts: tuple[str, ...] = ()) -> PortType:
    """Add a value type that ports and params may name."""
    t = PortType(name, check, doc, frozenset(accepts))
    _TYPES[name] = t
    return t


def get_type(name: str) -> PortType:
    try:
        return _TYPES[name]
    except KeyError:
        raise KeyError(f"unknown type {name!r} (known: {', '.join(sorted(_TYPES))})") from None


def known_types() -> list[str]:
    return sorted(_TYPES)


def compatible(written: str, read: str) -> bool:
    """Can a value written as ``written`` be read by a port typed ``read``?"""
    if written == read or "any" in (written, read):
        return True
    return written in _TYPES[read].accepts


def _is_vec(n: int) -> Callable[[Any], bool]:
    def check(v: Any) -> bool:
        if isinstance(v, np.ndarray):
            return v.shape == (n,) and np.issubdtype(v.dtype, np.number)
        return isinstance(v, (list, tuple)) and len(v) == n and all(_is_num(x) for x in v)

    return check


def _is_num(v: Any) -> bool:
    t = type(v)
    if t is float or t is int:  # the common case, without the ABC machinery
        return True
    return isinstance(v, (Real, np.floating, np.integer)) and t is not bool


def _is_int(v: Any) -> bool:
    t = type(v)
    if t is int:
        return True
    return isinstance(v, (Integral, np.integer)) and t is not bool


def _is_pose(v: Any) -> bool:
    """A pose is a 4x4 homogeneous matrix, or anything with a 4x4 ``homogeneous`` (pin.SE3)."""
    m = getattr(v, "homogeneous", v)
    return isinstance(m, np.ndarray) and m.shape == (4, 4)


register_type("any", lambda v: True, "any value; never checked")
register_type("bool", lambda v: isinstance(v, (bool, np.bool_)), "true/false")
register_type("int", _is_int, "integer")
register_type("float", _is_num, "real number (an int is accepted)", accepts=("int",))
register_type("str", lambda v: isinstance(v, str), "text")
register_type("list", lambda v: isinstance(v, (list, tuple)), "list of values")
register_type("dict", lambda v: isinstance(v, dict), "mapping of values")
register_type("vec2", _is_vec(2), "2 numbers (e.g. pixel u, v)")
register_type("vec3", _is_vec(3), "3 numbers (e.g. a point in metres, world frame unless named)")
register_type("quat", _is_vec(4), "unit quaternion w, x, y, z")
register_type("joints", lambda v: isinstance(v, (list, tuple, np.ndarray)) and len(v) > 0, "joint vector, rad or m")
register_type("pose", _is_pose, "rigid transform X_WF as a 4x4 homogeneous matrix or pin.SE3")
register_type("expr", lambda v: isinstance(v, str), "a condition over blackboard values, e.g. \"{force_n} > 2\"")
register_type("image", lambda v: isinstance(v, np.ndarray) and v.ndim in (2, 3), "H x W (x C) image array")
