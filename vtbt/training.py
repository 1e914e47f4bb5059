"""Training commands: ``vtbt train NAME ...``. A skill package registers its trainer by name, so
the command line never names a skill; each trainer parses its own arguments."""

from __future__ import annotations

from typing import Callable

from .errors import VtbtError

_TRAINERS: dict[str, tuple[Callable[[list[str]], int], str]] = {}


def register_trainer(name: str, doc: str) -> Callable[[Callable[[list[str]], int]], Callable[[list[str]], int]]:
    def deco(fn: Callable[[list[str]], int]) -> Callable[[list[str]], int]:
        _TRAINERS[name] = (fn, doc)
        return fn

    return deco


def trainers() -> dict[str, str]:
    from .bt.registry import discover

    discover()  # skill packages register their trainers when imported
    return {k: doc for k, (_, doc) in sorted(_TRAINERS.items())}


def run_trainer(name: str, argv: list[str]) -> int:
    known = trainers()
    if name not in known:
        raise VtbtError(f"no trainer '{name}' (available: {', '.join(known) or 'none'})")
    return _TRAINERS[name][0](argv)
