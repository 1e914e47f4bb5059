"""Status observation for every vtbt node: the event log's source, at near-zero tick cost.

Each node's ``status`` is a property; the setter records a transition only when the status
really changes, so a steady RUNNING tree logs nothing and the cost per node-tick stays flat as
the tree grows. Resets of finished nodes to INVALID are bookkeeping and are not logged; a RUNNING
node going INVALID was pre-empted and is logged as HALTED.
"""

from __future__ import annotations

import json
import time
from typing import IO, Any, Callable

from py_trees.common import Status

RUNNING, INVALID, FAILURE = Status.RUNNING, Status.INVALID, Status.FAILURE
_LABEL = {Status.SUCCESS: "SUCCESS", Status.FAILURE: "FAILURE", Status.RUNNING: "RUNNING", Status.INVALID: "HALTED"}
_FROM = {**_LABEL, Status.INVALID: "IDLE"}


class Observed:
    """Mixin placed before a py_trees class: observes status changes for the event log."""

    _vt_status: Status = INVALID
    _vt_monitor: "Monitor | None" = None
    _vt_path: str = ""
    _vt_originates: bool = True  # a FAILURE here is its own (leaves, timeouts), not a child's

    def _vt_get_status(self) -> Status:
        return self._vt_status

    def _vt_set_status(self, new: Status) -> None:
        old = self._vt_status
        if new is not old:
            if new.__class__ is not Status:
                raise TypeError(f"{type(self).__name__}.status is the node's py_trees Status, not {new!r}: "
                                "give your attribute another name")
            self._vt_status = new
            m = self._vt_monitor
            if m is not None and (new is not INVALID or old is RUNNING):
                m.record(self, old, new)

    status = property(_vt_get_status, _vt_set_status)


class Monitor:
    """Collects transitions during a tick; the runner stamps and flushes them after it.

    Args:
        sink: where JSON lines go (a file opened by the runner), or None to keep them in memory.
        clock: returns the robot clock in seconds (simulated or wall).
    """

    def __init__(self, sink: IO[str] | None, clock: Callable[[], float]):
        self.sink = sink
        self.clock = clock
        self.pending: list[tuple[float, str, Status, Status, str]] = []
        self.kept: list[dict[str, Any]] = []  # when there is no sink
        self.cause: tuple[str, str] | None = None  # (node path, reason) of the latest originating failure
        self.t0_wall = time.time()
        self.tick = 0

    def record(self, node: Observed, old: Status, new: Status) -> None:
        reason = ""
        if new is FAILURE:
            reason = getattr(node, "feedback_message", "") or ""
            inner = self.cause is not None and self.cause[0].startswith(node._vt_path + "/")
            if node._vt_originates and (reason or not inner):  # a decorator passing on its child's failure keeps the child as the cause
                self.cause = (node._vt_path, reason)
            elif self.cause is not None:
                reason = reason or f"because {self.cause[0]} failed"
        self.pending.append((time.time(), node, old, new, reason))

    def write(self, record: dict[str, Any]) -> None:
        if self.sink is None:
            self.kept.append(record)
        else:
            self.sink.write(json.dumps(record, default=str) + "\n")

    def flush(self) -> None:
        """Stamp this tick's transitions with the robot clock and write them out."""
        if self.pending:
            sim = round(self.clock(), 6)
            t0, tick, sink = self.t0_wall, self.tick, self.sink
            for wall, node, old, new, reason in self.pending:
                if sink is None:
                    rec = {"event": "status", "tick": tick, "sim_s": sim, "wall_s": round(wall - t0, 6),
                           "node": node._vt_path, "from": _FROM[old], "to": _LABEL[new]}
                    if reason:
                        rec["reason"] = reason
                    self.kept.append(rec)
                    continue
                pj = node.__dict__.get("_vt_path_json")
                if pj is None:
                    pj = node._vt_path_json = json.dumps(node._vt_path)
                why = f', "reason": {json.dumps(reason)}' if reason else ""
                sink.write(f'{{"event": "status", "tick": {tick}, "sim_s": {sim}, "wall_s": {wall - t0:.6f}, '
                           f'"node": {pj}, "from": "{_FROM[old]}", "to": "{_LABEL[new]}"{why}}}\n')
            self.pending.clear()
        if self.sink is not None:
            self.sink.flush()
        self.tick += 1

    def events(self) -> list[dict[str, Any]]:
        return self.kept


def attach(root: Any, monitor: Monitor | None) -> None:
    """Point every vtbt node under ``root`` at ``monitor`` (None switches logging off)."""
    for node in root.iterate():
        if isinstance(node, Observed):
            node._vt_monitor = monitor
