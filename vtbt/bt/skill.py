"""The Skill base class: a py_trees leaf with declared params and typed ports.

Lifecycle (py_trees): ``__init__`` is cheap and offline (renders without a robot), ``setup()``
acquires robot parts once, ``initialise()`` runs on each activation, ``update()`` does one
non-blocking step per tick, ``terminate()`` cancels outside work. vtbt calls ``terminate`` at most
once per activation even under a Parallel.

Skills see only ``self.ctx.robot`` (robot interfaces), ``self.clock_s()`` (the robot's clock) and
their ports; never a backend.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Any, ClassVar, Iterator

import py_trees
from py_trees.common import Status

from ..errors import PortError
from .monitor import Observed
from .ports import Literal, Param, Port
from .types import get_type

_STORAGE = py_trees.blackboard.Blackboard.storage
_RUNNING, _INVALID = Status.RUNNING, Status.INVALID  # py_trees' own store: its tools see vtbt keys


def value_of(binding: Any) -> Any:
    """A port binding's value now: a full blackboard key (str) or a Literal. KeyError if unset."""
    if binding.__class__ is str:
        return _STORAGE[binding]
    return binding.value


class BoundExpr:
    """A condition bound to full blackboard keys: what a node evaluates at tick time."""

    def __init__(self, expr: Any, refs: dict[str, Any]):
        self.expr = expr
        self.refs = refs  # ref name -> full key (str) or Literal
        self.source = expr.source

    def lookup(self, ref: str) -> Any:
        from .expr import ExprEvalError

        try:
            return value_of(self.refs[ref])
        except KeyError:
            raise ExprEvalError(f"{{{ref}}} has no value yet") from None

    def evaluate(self) -> Any:
        """The value now; raises ExprEvalError when a key has no value or an operand is wrong."""
        return self.expr.evaluate(self.lookup)

    def values(self) -> str:
        """``name=value`` of every key it reads, for failure reasons."""
        out = []
        for r in dict.fromkeys(k for k, _ in self.expr.keys):
            try:
                v = repr(self.lookup(r))
            except Exception:  # noqa: BLE001
                v = "<unset>"
            out.append(f"{r}={v if len(v) <= 40 else v[:37] + '...'}")
        return ", ".join(out)


class RunContext:
    """What the runner gives every node of one tree: the robot's clock and its parts."""

    def __init__(self, clock: Any = None, robot: Any = None, log: Any = None):
        self.clock = clock  # has now_s(); owned by the backend
        self.robot = robot
        self.log = log or (lambda record: None)  # writes one record into the run's event log


class Leaf(Observed, py_trees.behaviour.Behaviour):
    """A vtbt leaf: py_trees' lifecycle, with a leaner tick and a once-only terminate.

    Same contract as ``Behaviour.tick``: ``initialise()`` when not RUNNING, ``update()``, and
    ``stop()`` (hence ``terminate()``) on any non-RUNNING result. It skips py_trees' per-tick
    debug-string formatting, which costs about as much as a simple leaf's whole update.
    """

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self._vt_status is not _RUNNING:
            self.initialise()
        new = self.update()
        if new.__class__ is not Status:
            raise TypeError(f"{self.name}: update() returned {new!r}, not a py_trees Status")
        if new is not _RUNNING:
            self.stop(new)
        self.status = new
        yield self

    def stop(self, new_status: Status) -> None:
        if new_status is _INVALID and self._vt_status is _INVALID:
            return  # already stopped (py_trees' Parallel and decorators may stop a child twice)
        self.terminate(new_status)
        self.status = new_status

    def initialise(self) -> None:
        self.feedback_message = ""


class Skill(Leaf):
    """Base of every registered skill. Subclasses declare ``params``, ``inputs`` and ``outputs``.

    SUCCESS/FAILURE/RUNNING mean what each skill's docstring says; a FAILURE carries its reason
    (``return self.fail("why")``), which the event log and run summary show.
    """

    skill_name: ClassVar[str] = ""
    params: ClassVar[dict[str, Param]] = {}
    inputs: ClassVar[dict[str, Port]] = {}
    outputs: ClassVar[dict[str, Port]] = {}

    @classmethod
    def filled_params(cls, params: dict[str, Any] | None = None) -> dict[str, Any]:
        """The params a node of this skill runs with: its own over the skill's defaults (also for
        commands that read a tree node's params without building the node)."""
        values = {k: p.default for k, p in cls.params.items()}
        values.update(params or {})
        return values

    @classmethod
    def params_problems(cls, params: dict[str, Any]) -> list[tuple[str, str]]:
        """(param, problem) for values that are each valid but wrong together; the loader reports
        them at the param's line, so a tree fails to load instead of failing at its first tick.
        ``params``: filled (defaults included)."""
        return []

    def __init__(
        self,
        name: str,
        params: dict[str, Any] | None = None,
        inputs: dict[str, Any] | None = None,
        outputs: dict[str, str] | None = None,
        ctx: RunContext | None = None,
    ):
        super().__init__(name=name)
        self.p = MappingProxyType(self.filled_params(params))
        # input port -> full blackboard key (str) or Literal; output port -> full key
        self._in: dict[str, Any] = {k: Literal(None if p.required else p.default) for k, p in self.inputs.items()}
        self._in.update(inputs or {})
        self._out: dict[str, str] = dict(outputs or {})
        self._out_check = {k: get_type(p.type).check for k, p in self.outputs.items()}
        self.ctx = ctx or RunContext()
        self._bb = self.attach_blackboard_client(name=name)
        for b in self._in.values():
            if isinstance(b, str):
                self._bb.register_key(key=b, access=py_trees.common.Access.READ)
        for key in self._out.values():
            self._bb.register_key(key=key, access=py_trees.common.Access.WRITE)

    # -- for skill authors --------------------------------------------------------------------
    def read(self, port: str) -> Any:
        """Value of an input port: the wired blackboard key's value, or its literal/default."""
        b = self._in[port]
        try:
            return value_of(b)
        except KeyError:
            raise PortError(f"{self.name}: input '{port}' reads {{{b}}}, which has no value yet") from None

    def has(self, port: str) -> bool:
        """Whether an input has a value to read now (wired key set, or a literal/default)."""
        b = self._in[port]
        return b in _STORAGE if b.__class__ is str else b.value is not None

    def wired(self, port: str) -> bool:
        """Whether the tree wires this input to a key or gives it a value (a default of None is neither):
        what setup can check before the blackboard has values."""
        b = self._in[port]
        return b.__class__ is str or b.value is not None

    def write(self, port: str, value: Any) -> None:
        """Set an output port; the value is checked against the port's declared type."""
        key = self._out.get(port)
        if key is None:
            if port not in self.outputs:
                raise PortError(f"{self.name}: skill {self.skill_name!r} has no output port {port!r}")
            return  # an unwired output is dropped by design
        if not self._out_check[port](value):
            raise PortError(
                f"{self.name}: output '{port}' is {self.outputs[port].type}, got {type(value).__name__} {value!r}"
            )
        _STORAGE[key] = value

    def fail(self, reason: str) -> Status:
        """Return FAILURE with a reason for the log: ``return self.fail("no contact")``."""
        self.feedback_message = reason
        return Status.FAILURE

    def clock_s(self) -> float:
        """The robot's clock: simulated seconds in MuJoCo, wall seconds on hardware."""
        return self.ctx.clock.now_s()

