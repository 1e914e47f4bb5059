"""The node set a YAML tree can use, as py_trees classes that report to the event log.

Composites keep BehaviorTree.CPP's meanings, so the YAML says which one it means:

============================  ============================================================
``sequence``                  BT.CPP Sequence: a RUNNING child is resumed on the next tick;
                              earlier SUCCESS children are not re-ticked.
``reactive_sequence``         BT.CPP ReactiveSequence: every tick restarts from the first
                              child; a failing condition halts the running child.
``fallback`` (``selector``)   BT.CPP Fallback: resumes the RUNNING child.
``reactive_fallback``         BT.CPP ReactiveFallback: re-checks higher-priority children
                              each tick and halts a lower one that was running.
``parallel``                  ticks all children; FAILURE as soon as one fails; SUCCESS when
                              all (``success: all``) or one (``success: one``) succeeded.
============================  ============================================================

Time-based decorators (``timeout``, ``rate_limit``) use the robot's clock from the backend, so a
timeout means the same in lockstep simulation and on hardware.
"""

from __future__ import annotations

from typing import Any, Iterator

from py_trees import composites, decorators
from py_trees.behaviour import Behaviour
from py_trees.common import OneShotPolicy, ParallelPolicy, Status

from .expr import Expr, ExprEvalError
from .monitor import Observed
from .skill import _STORAGE, BoundExpr, Leaf, RunContext

RUNNING, SUCCESS, FAILURE, INVALID = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID


class Sequence(Observed, composites.Sequence):
    _vt_originates = False


class Fallback(Observed, composites.Selector):
    _vt_originates = False


class Parallel(Observed, composites.Parallel):
    _vt_originates = False


class Retry(Observed, decorators.Retry):
    _vt_originates = False


class Repeat(Observed, decorators.Repeat):
    _vt_originates = False


class RunOnce(Observed, decorators.OneShot):
    _vt_originates = False


class ForceSuccess(Observed, decorators.FailureIsSuccess):
    pass


class ForceFailure(Observed, decorators.SuccessIsFailure):
    def update(self) -> Status:
        s = super().update()
        self._vt_originates = self.decorated.status is SUCCESS  # a child's failure stays the child's
        if s is FAILURE and self._vt_originates:
            self.feedback_message = f"forced failure ({self.decorated.name} succeeded)"
        return s


class Inverter(Observed, decorators.Inverter):
    def update(self) -> Status:
        s = super().update()
        if s is FAILURE:
            self.feedback_message = f"inverted: {self.decorated.name} succeeded"
        return s


class Subtree(Observed, decorators.PassThrough):
    """The node an ``include:`` becomes: one named box around the included tree's root."""

    _vt_originates = False

    def __init__(self, name: str, child: Behaviour, file: str):
        super().__init__(name=name, child=child)
        self.file = file


class Timeout(Observed, decorators.Decorator):
    """FAILURE if the child has not finished ``seconds`` after activation (robot clock).

    The child is halted (``terminate``) at the deadline, before it is ticked again.
    """

    def __init__(self, name: str, child: Behaviour, seconds: float, ctx: RunContext):
        super().__init__(name=name, child=child)
        self.seconds = seconds
        self.ctx = ctx
        self.deadline_s = 0.0

    def initialise(self) -> None:
        self.deadline_s = self.ctx.clock.now_s() + self.seconds
        self.feedback_message = ""

    def tick(self) -> Iterator[Behaviour]:
        if self.status is not RUNNING:
            self.initialise()
        if self.ctx.clock.now_s() >= self.deadline_s - 1e-9:
            self.feedback_message = f"timed out after {self.seconds:g} s ({self.decorated.name} still running)"
            self.stop(FAILURE)  # halts the running child
            yield self
            return
        yield from self.decorated.tick()
        new = self.decorated.status
        if new is not RUNNING:
            self.stop(new)
        self.status = new
        yield self

    def update(self) -> Status:  # pragma: no cover - tick() decides
        return self.decorated.status


class RateLimit(Observed, decorators.Decorator):
    """Ticks the child at most ``hz`` times per robot-clock second; RUNNING in between."""

    _vt_originates = False

    def __init__(self, name: str, child: Behaviour, hz: float, ctx: RunContext):
        super().__init__(name=name, child=child)
        self.period_s = 1.0 / hz
        self.ctx = ctx
        self.last_s = -float("inf")

    def tick(self) -> Iterator[Behaviour]:
        now = self.ctx.clock.now_s()
        if self.status is RUNNING and now - self.last_s < self.period_s - 1e-9:
            yield self  # child not ticked: still RUNNING
            return
        self.last_s = now
        yield from super().tick()

    def update(self) -> Status:
        return self.decorated.status


class Condition(Leaf):
    """SUCCESS when the expression is true on the blackboard now, FAILURE otherwise."""

    def __init__(self, name: str, expr: Expr, keys: dict[str, Any]):
        super().__init__(name=name)
        self.expr = expr
        self.bound = BoundExpr(expr, keys)

    def update(self) -> Status:
        try:
            ok = self.bound.evaluate()
        except ExprEvalError as e:
            self.feedback_message = f"condition '{self.expr.source}' could not be evaluated: {e}"
            return FAILURE
        if ok:
            return SUCCESS
        shown = self.bound.values()
        self.feedback_message = f"condition '{self.expr.source}' was false" + (f" ({shown})" if shown else "")
        return FAILURE


class SetValues(Leaf):
    """Writes constants to blackboard keys, then SUCCESS. For seeding and resetting values."""

    def __init__(self, name: str, values: dict[str, Any]):
        super().__init__(name=name)
        self.values = values  # full key -> value

    def update(self) -> Status:
        _STORAGE.update(self.values)
        return SUCCESS


def make_sequence(name: str, children: list[Behaviour], memory: bool) -> Behaviour:
    return Sequence(name=name, memory=memory, children=children)


def make_fallback(name: str, children: list[Behaviour], memory: bool) -> Behaviour:
    return Fallback(name=name, memory=memory, children=children)


def make_parallel(name: str, children: list[Behaviour], success: str, synchronise: bool) -> Behaviour:
    policy = ParallelPolicy.SuccessOnAll(synchronise=synchronise) if success == "all" else ParallelPolicy.SuccessOnOne()
    return Parallel(name=name, policy=policy, children=children)


def make_run_once(name: str, child: Behaviour) -> Behaviour:
    return RunOnce(name=name, child=child, policy=OneShotPolicy.ON_COMPLETION)


__all__ = [
    "Condition", "Fallback", "ForceFailure", "ForceSuccess", "Inverter", "Parallel", "RateLimit", "Repeat",
    "Retry", "RunOnce", "Sequence", "SetValues", "Subtree", "Timeout",
]
