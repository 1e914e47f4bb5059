"""Test-only skills: scripted leaves in the style of py_trees' StatusQueue."""

from __future__ import annotations

from collections import defaultdict

import pytest
from py_trees.common import Status

from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill

CALLS: dict[str, list[str]] = defaultdict(list)  # node name -> ["init", "update:R", "term:INVALID", ...]
_CODES = {"R": Status.RUNNING, "S": Status.SUCCESS, "F": Status.FAILURE}


@register_skill("scripted")
class Scripted(Skill):
    """Returns the statuses of ``script`` (R/S/F letters), one per tick, then repeats the last."""

    params = {"script": Param("str", "S", "statuses, one letter per tick of an activation"),
              "across": Param("bool", False, "continue the script across activations instead of restarting")}
    _pos: dict[str, int] = {}
    outputs = {"ticks": Port("int", "ticks of the current activation")}

    def initialise(self) -> None:
        super().initialise()
        self.i = self._pos.get(self.name, 0) if self.p["across"] else 0
        CALLS[self.name].append("init")

    def update(self) -> Status:
        s = self.p["script"]
        code = s[min(self.i, len(s) - 1)]
        self.i += 1
        self._pos[self.name] = self.i
        CALLS[self.name].append("update:" + code)
        self.write("ticks", self.i)
        if code == "F":
            return self.fail(f"scripted failure at tick {self.i}")
        return _CODES[code]

    def terminate(self, new_status: Status) -> None:
        CALLS[self.name].append("term:" + new_status.name)


@register_skill("raises")
class Raises(Skill):
    """Raises on its first tick: how a bug in a skill is reported."""

    def update(self) -> Status:
        raise RuntimeError("gripper driver exploded")


@pytest.fixture(autouse=True)
def _clear_calls():
    CALLS.clear()
    Scripted._pos.clear()
    yield
    CALLS.clear()


@pytest.fixture
def as_built():
    """Switch a hanging-station backend to the shirt as built (both shoulders on the hanger arms)
    instead of the settled half-inserted start, for its next episode."""
    import types

    def switch(backend) -> None:
        ep = backend.episode_module
        backend.episode_module = types.SimpleNamespace(labels=ep.labels, randomize=lambda model, data, rng: {})

    return switch
