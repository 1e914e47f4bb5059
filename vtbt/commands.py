"""Commands that skill packages add to the command line: ``vtbt train|collect|eval|bench NAME ...``.

A skill package registers a command under a group and a name, so the command line never imports a
skill; each command parses its own arguments (``vtbt GROUP NAME --help``)."""

from __future__ import annotations

from typing import Callable

from .errors import VtbtError

GROUPS = ("train", "collect", "eval", "bench")
Command = Callable[[list[str]], int]
_COMMANDS: dict[tuple[str, str], tuple[Command, str]] = {}


def register_command(group: str, name: str, doc: str) -> Callable[[Command], Command]:
    if group not in GROUPS:
        raise ValueError(f"unknown command group {group!r} (one of {', '.join(GROUPS)})")

    def deco(fn: Command) -> Command:
        _COMMANDS[(group, name)] = (fn, doc)
        return fn

    return deco


def commands(group: str) -> dict[str, str]:
    from .bt.registry import discover

    discover()  # skill packages register their commands when imported
    return {n: doc for (g, n), (_, doc) in sorted(_COMMANDS.items()) if g == group}


def run_command(group: str, name: str, argv: list[str]) -> int:
    known = commands(group)
    if name not in known:
        raise VtbtError(f"no '{group}' command '{name}' (available: {', '.join(known) or 'none'})")
    return _COMMANDS[(group, name)][0](argv)
