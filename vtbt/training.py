"""Training commands: ``vtbt train NAME ...`` (see :mod:`vtbt.commands`)."""

from __future__ import annotations

from typing import Callable

from .commands import Command, commands, register_command, run_command


def register_trainer(name: str, doc: str) -> Callable[[Command], Command]:
    return register_command("train", name, doc)


def trainers() -> dict[str, str]:
    return commands("train")


def run_trainer(name: str, argv: list[str]) -> int:
    return run_command("train", name, argv)
