"""The tick loop: a validated tree ticked at a fixed rate against the backend's clock.

A run ends in one of four ways, each with its own exit status (see :data:`EXIT`):
SUCCESS or FAILURE of the root, HALTED (Ctrl-C, SIGTERM or the time limit: running behaviours
get ``terminate()`` once, the robot is told to stop, the log is flushed), or ERROR (a skill
raised: the tree is halted the same way and the exception is in the log).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Iterator

import py_trees
from py_trees.common import Status

from ..backends.base import Backend
from ..bt.loader import LoadedTree
from ..bt.monitor import Monitor, attach
from ..bt.skill import _STORAGE, RunContext
from ..errors import PortError, VtbtError

EXIT = {"SUCCESS": 0, "FAILURE": 1, "INVALID_INPUT": 2, "HALTED": 3, "ERROR": 4}


@dataclass
class RunResult:
    status: str  # SUCCESS | FAILURE | HALTED | ERROR
    ticks: int
    sim_s: float
    wall_s: float
    failed_node: str = ""
    reason: str = ""
    log_path: str = ""
    events: list[dict[str, Any]] = field(default_factory=list)  # when no log file was written
    blackboard: dict[str, Any] = field(default_factory=dict)
    root: Any = None

    @property
    def exit_code(self) -> int:
        return EXIT[self.status]

    @property
    def outputs(self) -> dict[str, Any]:
        """The root scope's keys (``/name``), by name: what the tree as a whole wrote."""
        return {k[1:]: v for k, v in self.blackboard.items() if k.count("/") == 1}


class _Stop:
    def __init__(self) -> None:
        self.signal: str = ""

    def __call__(self, signum: int, frame: Any) -> None:
        self.signal = signal.Signals(signum).name


@contextlib.contextmanager
def _signals(stop: _Stop) -> Iterator[None]:
    """Turn SIGINT/SIGTERM into a flag checked between ticks (main thread only)."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def _culprit(tb: Any) -> str:
    """Path of the deepest vtbt node on the stack of an exception."""
    path = ""
    while tb is not None:
        me = tb.tb_frame.f_locals.get("self")
        if isinstance(me, py_trees.behaviour.Behaviour) and getattr(me, "_vt_path", ""):
            path = me._vt_path
        tb = tb.tb_next
    return path


def run(
    tree: LoadedTree,
    backend: Backend,
    *,
    rate_hz: float | None = None,
    max_time_s: float | None = None,
    max_ticks: int | None = None,
    seed: int | None = None,
    log_dir: str | None = None,
    blackboard: dict[str, Any] | None = None,
    log_events: bool = True,
    record: bool = False,
) -> RunResult:
    """Tick ``tree`` on ``backend`` until the root finishes, a signal arrives or a limit is hit.

    Args:
        rate_hz: tick rate; default the tree's ``tick_hz`` or 20 Hz.
        max_time_s: robot-clock seconds after which the run is HALTED.
        log_dir: where ``events.jsonl`` goes; None keeps events in memory (``RunResult.events``).
        record: also write every sensor stream, robot state and command to ``log_dir``
            (:mod:`vtbt.runtime.recorder`).
        blackboard: values set before the first tick (keys without the leading '/').
    """
    rate = rate_hz or tree.tick_hz or 20.0
    if rate <= 0:
        raise VtbtError(f"tick rate must be > 0 Hz, got {rate}")
    period = 1.0 / rate
    missing = [k for k, p in tree.file.inputs.items() if p.required and k not in (blackboard or {})]
    if missing:
        raise VtbtError(f"tree '{tree.name}' needs input(s) {', '.join(missing)}: pass --set NAME=VALUE")

    py_trees.blackboard.Blackboard.clear()
    _STORAGE.update(tree.initial)
    for k, v in (blackboard or {}).items():
        _STORAGE[k if k.startswith("/") else "/" + k] = v

    sink: IO[str] | None = None
    log_path = ""
    if log_dir is not None and log_events:
        Path(log_dir).mkdir(parents=True, exist_ok=True)
        log_path = os.path.join(log_dir, "events.jsonl")
        sink = open(log_path, "w", encoding="utf-8", buffering=1 << 16)
    monitor = Monitor(sink, lambda: backend.clock.now_s())
    status, failed, reason = "HALTED", "", ""
    ticks = 0
    recorder = None
    wall0 = time.monotonic()
    root = None
    try:
        backend.start(seed)
        ctx = RunContext(clock=backend.clock, robot=backend.robot, log=monitor.write)
        root = tree.build(ctx, seed_blackboard=False)  # seeded above: build must not undo the caller's values
        bt = py_trees.trees.BehaviourTree(root)
        if log_events:
            attach(root, monitor)
        if record and log_dir is not None and backend.robot is not None:
            from .recorder import Recorder

            recorder = Recorder(log_dir, backend.robot, {"tree": tree.name, "file": tree.file.path, "rate_hz": rate,
                                                         "seed": seed, **backend.describe()})
            for p in backend.robot.parts.values():
                if hasattr(p, "on_command"):
                    p.on_command = recorder.command
        monitor.write({"event": "start", "tree": tree.name, "file": tree.file.path, "rate_hz": rate, "seed": seed,
                       "nodes": tree.node_count, "time": time.strftime("%Y-%m-%dT%H:%M:%S%z"), **backend.describe()})
        try:
            bt.setup(timeout=30.0, robot=backend.robot, clock=backend.clock)
        except VtbtError:
            raise
        except Exception as e:  # noqa: BLE001 - a skill could not acquire its parts
            raise VtbtError(f"setup failed in {_culprit(e.__traceback__) or 'the tree'}: {type(e).__name__}: {e}") from e
        stop = _Stop()
        with _signals(stop):
            while True:
                try:
                    ticks += 1
                    bt.tick()
                except Exception as e:  # noqa: BLE001 - halt safely, report the node
                    failed = _culprit(e.__traceback__)
                    kind = "" if isinstance(e, PortError) else f"{type(e).__name__}: "
                    reason = f"{kind}{e}"
                    monitor.write({"event": "error", "sim_s": backend.clock.now_s(), "node": failed, "reason": reason,
                                   "traceback": traceback.format_exc()})
                    status = "ERROR"
                    break
                monitor.flush()
                if recorder is not None:
                    recorder.tick(backend.clock.now_s())
                s = root.status
                if s is Status.SUCCESS or s is Status.FAILURE:
                    status = s.name
                    if s is Status.FAILURE and monitor.cause:
                        failed, reason = monitor.cause
                    break
                if stop.signal:
                    reason = f"interrupted by {stop.signal}"
                    break
                if max_ticks is not None and ticks >= max_ticks:
                    reason = f"tick limit {max_ticks} reached"
                    break
                if max_time_s is not None and backend.clock.now_s() + period > max_time_s + 1e-9:
                    reason = f"time limit {max_time_s:g} s reached"
                    break
                backend.advance(period)
        if status in ("HALTED", "ERROR"):
            running = [n._vt_path for n in root.iterate() if n.status is Status.RUNNING and not n.children]
            if running and status == "HALTED":
                reason = f"{reason}; halted while running {', '.join(running)}"
            _halt(root, monitor)
    finally:
        with contextlib.suppress(Exception):
            backend.stop_motion()
        summary = {"event": "summary", "status": status, "ticks": ticks,
                   "sim_s": round(backend.clock.now_s(), 6), "wall_s": round(time.monotonic() - wall0, 6)}
        if failed:
            summary["failed_node"] = failed
        if reason:
            summary["reason"] = reason
        monitor.write(summary)
        if sink is not None:
            sink.close()
        if recorder is not None:
            recorder.close()
            for p in backend.robot.parts.values():
                if hasattr(p, "on_command"):
                    p.on_command = None
        with contextlib.suppress(Exception):
            backend.close()
    return RunResult(status=status, ticks=ticks, sim_s=summary["sim_s"], wall_s=summary["wall_s"],
                     failed_node=failed, reason=reason, log_path=log_path, events=monitor.events(),
                     blackboard=dict(_STORAGE), root=root)


def _halt(root: Any, monitor: Monitor) -> None:
    """Pre-empt everything still running: each running behaviour's terminate() runs once."""
    try:
        root.stop(Status.INVALID)
    except Exception as e:  # noqa: BLE001 - a failing terminate must not hide the rest
        monitor.write({"event": "error", "node": _culprit(e.__traceback__), "reason": f"terminate raised {e!r}"})
    monitor.flush()


def read_log(path: str) -> list[dict[str, Any]]:
    """Events of a run (a run directory or its events.jsonl); a truncated last line is skipped."""
    p = Path(path)
    if p.is_dir():
        p = p / "events.jsonl"
    if not p.is_file():
        raise VtbtError(f"no event log at {path}")
    out = []
    lines = p.read_text(encoding="utf-8").splitlines()
    for i, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError as e:
            if i == len(lines):  # the run was killed mid-write: everything before is intact
                break
            raise VtbtError(f"{p}:{i}: not a JSON event line: {e.msg}") from None
    return out


def format_timeline(events: list[dict[str, Any]], out: IO[str] = sys.stdout) -> None:
    """A readable timeline of a run's events."""
    for ev in events:
        kind = ev.get("event")
        if kind == "start":
            out.write(f"run of '{ev.get('tree')}' ({ev.get('file')}) on {ev.get('backend')} at {ev.get('rate_hz')} Hz, "
                      f"seed {ev.get('seed')}, {ev.get('nodes')} nodes, {ev.get('time')}\n")
            out.write(f"{'sim_s':>9} {'wall_s':>9}  {'status':<8} node\n")
        elif kind == "status":
            why = f"  -- {ev['reason']}" if ev.get("reason") else ""
            out.write(f"{ev['sim_s']:9.3f} {ev['wall_s']:9.3f}  {ev['to']:<8} {ev['node']}{why}\n")
        elif kind == "error":
            out.write(f"{ev.get('sim_s', 0):9.3f} {'':9}  {'ERROR':<8} {ev.get('node')}  -- {ev.get('reason')}\n")
        elif kind == "log":
            val = f" = {ev['value']!r}" if "value" in ev else ""
            out.write(f"{ev.get('sim_s', 0):9.3f} {'':9}  {ev.get('level', 'info').upper():<8} {ev.get('node')}: "
                      f"{ev.get('message')}{val}\n")
        elif kind == "summary":
            line = f"=> {ev['status']} after {ev['ticks']} ticks, {ev['sim_s']:.3f} s robot time, {ev['wall_s']:.3f} s wall"
            if ev.get("failed_node"):
                line += f"\n   failed: {ev['failed_node']}: {ev.get('reason', '')}"
            elif ev.get("reason"):
                line += f" ({ev['reason']})"
            out.write(line + "\n")
