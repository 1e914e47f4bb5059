"""Test one skill (or a small tree) in isolation, against a chosen backend.

Also a pytest plugin (registered by the package): the ``vtbt_harness`` fixture gives a
:class:`Harness` and clears the process-global blackboard around each test::

    def test_wait_takes_its_time(vtbt_harness):
        res = vtbt_harness.run_skill("wait", params={"duration_s": 0.3})
        assert res.status == "SUCCESS"
        assert res.outputs["waited_s"] == pytest.approx(0.3, abs=0.021)
        assert res.sim_s >= 0.3

Inputs are given as Python values (numpy arrays included) and reach the skill through the
blackboard exactly as in a tree; outputs come back by port name.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from typing import Any

import py_trees
import yaml

from .backends.base import Backend, make_backend
from .bt.loader import load_tree
from .bt.registry import get_skill
from .errors import VtbtError
from .runtime.runner import RunResult, run

try:
    import pytest
except ImportError:  # pragma: no cover - harness used outside pytest
    pytest = None  # type: ignore[assignment]


@dataclass
class HarnessResult:
    status: str  # SUCCESS | FAILURE | HALTED | ERROR
    outputs: dict[str, Any]
    events: list[dict[str, Any]]
    reason: str
    failed_node: str
    sim_s: float
    ticks: int
    blackboard: dict[str, Any] = field(default_factory=dict)
    run: RunResult | None = None

    def statuses(self, node_suffix: str) -> list[str]:
        """The status sequence a node went through (matched by the end of its path)."""
        return [e["to"] for e in self.events if e.get("event") == "status" and e["node"].endswith(node_suffix)]


class Harness:
    """Runs skills and trees to completion and returns what happened."""

    def __init__(self, backend: str | Backend = "mock", rate_hz: float = 50.0, max_time_s: float = 30.0):
        self.backend = backend
        self.rate_hz = rate_hz
        self.max_time_s = max_time_s

    def _backend(self, backend: str | Backend | None, robot: str | None = None) -> Backend:
        if robot is not None:  # a robot means the embedded simulator unless a backend is named
            return make_backend(backend if isinstance(backend, str) else "mujoco", robot=robot)
        b = backend or self.backend
        return make_backend(b) if isinstance(b, str) else b

    def run_skill(
        self,
        skill: str,
        params: dict[str, Any] | None = None,
        inputs: dict[str, Any] | None = None,
        backend: str | Backend | None = None,
        max_time_s: float | None = None,
        rate_hz: float | None = None,
        seed: int | None = 0,
        robot: str | None = None,
    ) -> HarnessResult:
        """Tick one skill with the given inputs until it finishes; returns its outputs by port.

        ``robot`` (a robot or setup under robots/) runs it on that robot in MuJoCo.
        """
        cls = get_skill(skill)
        if cls is None:
            raise VtbtError(f"unknown skill {skill!r}")
        inputs = dict(inputs or {})
        unknown = set(inputs) - set(cls.inputs)
        if unknown:
            raise VtbtError(f"skill {skill!r} has no input(s) {', '.join(sorted(unknown))}")
        node: dict[str, Any] = {"skill": skill, "name": skill}
        if params:
            node["params"] = params
        if inputs:
            node["inputs"] = {k: "{" + k + "}" for k in inputs}
        if cls.outputs:
            node["outputs"] = {k: "{" + k + "}" for k in cls.outputs}
        doc = {"tree": f"test_{skill}", "root": node}
        res = self._run_doc(doc, inputs, self._backend(backend, robot), max_time_s, rate_hz, seed)
        res.outputs = {k: res.blackboard[f"/{k}"] for k in cls.outputs if f"/{k}" in res.blackboard}
        return res

    def run_tree(
        self,
        tree: str | dict[str, Any],
        blackboard: dict[str, Any] | None = None,
        backend: str | Backend | None = None,
        max_time_s: float | None = None,
        rate_hz: float | None = None,
        seed: int | None = 0,
        robot: str | None = None,
    ) -> HarnessResult:
        """Run a tree given as a file path, YAML text or a dict; outputs are the root scope's keys.

        The robot is ``robot``, else the tree's ``robot:`` (on MuJoCo unless ``backend`` says otherwise).
        """
        if robot is not None:
            backend = self._backend(backend, robot)
        if isinstance(tree, dict):
            return self._run_doc(tree, blackboard or {}, backend, max_time_s, rate_hz, seed)
        if os.path.isfile(tree):
            return self._run_path(tree, blackboard or {}, backend, max_time_s, rate_hz, seed)
        return self._run_doc(yaml.safe_load(tree), blackboard or {}, backend, max_time_s, rate_hz, seed)

    def _run_doc(self, doc: dict[str, Any], bb: dict[str, Any], backend: Any, max_time_s: Any, rate_hz: Any,
                 seed: Any) -> HarnessResult:
        with tempfile.TemporaryDirectory(prefix="vtbt-harness-") as d:
            path = os.path.join(d, "tree.yaml")
            with open(path, "w", encoding="utf-8") as f:
                yaml.safe_dump(doc, f, sort_keys=False)
            return self._run_path(path, bb, backend, max_time_s, rate_hz, seed)

    def _run_path(self, path: str, bb: dict[str, Any], backend: Any, max_time_s: Any, rate_hz: Any,
                  seed: Any) -> HarnessResult:
        tree = load_tree(path, provided=set(bb))
        if backend is None and tree.file.robot:
            backend = self._backend(None, tree.file.robot)
        r = run(tree, self._backend(backend), rate_hz=rate_hz or self.rate_hz, max_time_s=max_time_s or self.max_time_s,
                seed=seed, blackboard=bb)
        return HarnessResult(status=r.status, outputs=r.outputs, events=r.events, reason=r.reason, failed_node=r.failed_node,
                             sim_s=r.sim_s, ticks=r.ticks, blackboard=r.blackboard, run=r)


if pytest is not None:

    @pytest.fixture
    def vtbt_harness() -> Any:
        """A :class:`Harness` on the mock backend; the blackboard is cleared before and after."""
        py_trees.blackboard.Blackboard.clear()
        yield Harness()
        py_trees.blackboard.Blackboard.clear()
