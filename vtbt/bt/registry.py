"""The skill registry: ``@register_skill("name")`` and discovery of every skill package.

Skills live in ``skills/<name>/`` (imported on first lookup) or in other installed packages
that declare a ``vtbt.skills`` entry point, so a lab can ship skills without touching vtbt.
"""

from __future__ import annotations

import importlib
import pkgutil
from importlib.metadata import entry_points
from typing import Callable, TypeVar

from ..errors import VtbtError
from .skill import Skill

S = TypeVar("S", bound=type[Skill])

_SKILLS: dict[str, type[Skill]] = {}
_IMPORT_PROBLEMS: dict[str, str] = {}
_discovered = False


def register_skill(name: str) -> Callable[[S], S]:
    """Class decorator: makes a Skill usable as ``skill: name`` in trees."""

    def deco(cls: S) -> S:
        if not (isinstance(cls, type) and issubclass(cls, Skill)):
            raise TypeError(f"@register_skill({name!r}) needs a vtbt Skill subclass, got {cls!r}")
        prev = _SKILLS.get(name)
        if prev is not None and prev.__qualname__ != cls.__qualname__:
            raise VtbtError(f"skill name {name!r} is taken by {prev.__module__}.{prev.__qualname__}")
        for port in set(cls.inputs) & set(cls.outputs):
            raise TypeError(f"skill {name!r}: port {port!r} is both an input and an output")
        cls.skill_name = name
        _SKILLS[name] = cls
        return cls

    return deco


def discover() -> None:
    """Import ``skills.*`` and entry-point plugins once; remember (not raise) broken imports."""
    global _discovered
    if _discovered:
        return
    _discovered = True
    try:  # found by name, like a plugin: the registry does not depend on any skill
        pkg = importlib.import_module("skills")
    except ImportError:  # pragma: no cover - vtbt installed without the skills package
        pkg = None
    if pkg is not None:
        for mod in pkgutil.iter_modules(pkg.__path__):
            _import(f"skills.{mod.name}")
    for ep in entry_points(group="vtbt.skills"):
        _import(ep.value)


def _import(module: str) -> None:
    try:
        importlib.import_module(module)
    except Exception as e:  # noqa: BLE001 - one broken skill must not hide the others
        _IMPORT_PROBLEMS[module] = f"{type(e).__name__}: {e}"


def get_skill(name: str) -> type[Skill] | None:
    discover()
    return _SKILLS.get(name)


def all_skills() -> dict[str, type[Skill]]:
    discover()
    return dict(sorted(_SKILLS.items()))


def import_problems() -> dict[str, str]:
    discover()
    return dict(_IMPORT_PROBLEMS)
