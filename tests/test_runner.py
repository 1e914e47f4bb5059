"""The tick loop: exit statuses, the event log, halting on signals, errors named by node."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from conftest import CALLS

from vtbt.backends.base import make_backend
from vtbt.bt.loader import load_tree
from vtbt.runtime.runner import read_log, run

ROOT = Path(__file__).parent.parent


def _tree(tmp_path, text, name="t.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_event_log_records_changes_and_a_summary_naming_the_failed_node(tmp_path):
    path = _tree(tmp_path, """
tree: pick
root:
  name: main
  sequence:
    - {skill: scripted, name: approach, params: {script: RRS}}
    - {skill: scripted, name: grasp, params: {script: RF}}
""")
    res = run(load_tree(path), make_backend("mock"), rate_hz=10, log_dir=str(tmp_path / "run"))
    assert res.status == "FAILURE" and res.exit_code == 1
    events = read_log(str(tmp_path / "run"))
    assert events[0]["event"] == "start" and events[-1]["event"] == "summary"
    assert events[-1]["failed_node"] == "pick/main/grasp"
    assert events[-1]["reason"] == "scripted failure at tick 2"
    changes = [(e["node"], e["to"]) for e in events if e["event"] == "status"]
    assert changes[:2] == [("pick/main/approach", "RUNNING"), ("pick/main", "RUNNING")]
    assert ("pick/main/grasp", "FAILURE") in changes
    sims = [e["sim_s"] for e in events if e["event"] == "status"]
    assert sims == sorted(sims) and abs(sims[-1] - 0.3) < 1e-9  # lockstep: 4th tick at 0.3 s
    # no event for ticks where nothing changed: approach R,R is logged once
    assert changes.count(("pick/main/approach", "RUNNING")) == 1


def test_a_raising_skill_halts_the_tree_and_names_the_node(tmp_path):
    path = _tree(tmp_path, """
tree: boom
root:
  parallel:
    - {skill: scripted, name: hold, params: {script: R}}
    - {skill: raises, name: driver}
""")
    res = run(load_tree(path), make_backend("mock"), log_dir=str(tmp_path / "run"))
    assert res.status == "ERROR" and res.exit_code == 4
    assert res.failed_node == "boom/parallel/driver"
    assert "gripper driver exploded" in res.reason
    assert CALLS["hold"].count("term:INVALID") == 1  # the running sibling was halted once
    ev = read_log(str(tmp_path / "run"))
    assert any(e["event"] == "error" and "Traceback" in e["traceback"] for e in ev)


def test_reading_an_unset_input_is_a_reported_error(tmp_path):
    path = _tree(tmp_path, "tree: t\nports: {inputs: {x: int}}\nroot:\n  skill: increment\n"
                           "  inputs: {value: \"{x}\"}\n  outputs: {result: \"{y}\"}\n")
    tree = load_tree(path)
    res = run(tree, make_backend("mock"), blackboard={"x": 1})
    assert res.status == "SUCCESS" and res.blackboard["/y"] == 2
    try:
        run(tree, make_backend("mock"))
    except Exception as e:  # noqa: BLE001
        assert "needs input(s) x" in str(e)
    else:
        raise AssertionError("missing tree input not reported")


def test_a_value_set_before_the_first_tick_overrides_the_trees_own(tmp_path):
    """``vtbt run --set`` (and a bench's blackboard) wins over the tree's ``blackboard:`` value: a
    search line moved from the command line must be the line searched (the tree's value had won)."""
    path = _tree(tmp_path, "tree: t\nblackboard: {x: 1}\nroot:\n  skill: increment\n"
                           "  inputs: {value: \"{x}\"}\n  outputs: {result: \"{y}\"}\n")
    tree = load_tree(path)
    assert run(tree, make_backend("mock")).blackboard["/y"] == 2
    res = run(tree, make_backend("mock"), blackboard={"x": 5})
    assert res.status == "SUCCESS" and res.blackboard["/y"] == 6


def test_time_limit_halts_with_status_3(tmp_path):
    path = _tree(tmp_path, "tree: t\nroot: {skill: scripted, name: forever, params: {script: R}}\n")
    res = run(load_tree(path), make_backend("mock"), rate_hz=20, max_time_s=1.0)
    assert res.status == "HALTED" and res.exit_code == 3
    assert CALLS["forever"][-1] == "term:INVALID" and CALLS["forever"].count("term:INVALID") == 1


def test_sigint_halts_cleanly_and_flushes_the_log(tmp_path):
    path = _tree(tmp_path, "tree: t\nroot: {skill: wait, name: long_wait, params: {duration_s: 60}}\n")
    rec = tmp_path / "rec"
    env = {**os.environ, "MUJOCO_GL": "egl"}
    proc = subprocess.Popen([sys.executable, "-m", "vtbt.cli", "run", path, "--backend", "wall", "--record", str(rec)],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    log = rec / "events.jsonl"
    deadline = time.time() + 60
    while time.time() < deadline and not (log.exists() and "RUNNING" in log.read_text()):
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 3, out + err
    assert "Traceback" not in out + err
    events = [json.loads(x) for x in log.read_text().splitlines()]
    assert events[-1]["event"] == "summary" and events[-1]["status"] == "HALTED"
    assert "SIGINT" in events[-1]["reason"]
    assert [e["to"] for e in events if e.get("node") == "t/long_wait"] == ["RUNNING", "HALTED"]


def test_sigterm_is_a_halt_too(tmp_path):
    path = _tree(tmp_path, "tree: t\nroot: {skill: wait, params: {duration_s: 60}}\n")
    rec = tmp_path / "rec"
    proc = subprocess.Popen([sys.executable, "-m", "vtbt.cli", "run", path, "--backend", "wall", "--record", str(rec)],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and not ((rec / "events.jsonl").exists() and "RUNNING" in (rec / "events.jsonl").read_text()):
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 3 and "SIGTERM" in (rec / "events.jsonl").read_text()


def test_mujoco_clock_is_lockstep_and_deterministic(tmp_path):
    path = _tree(tmp_path, "tree: t\nroot: {skill: wait, params: {duration_s: 0.5}, outputs: {waited_s: \"{w}\"}}\n")
    a = run(load_tree(path), make_backend("mujoco"), rate_hz=50, seed=3)
    b = run(load_tree(path), make_backend("mujoco"), rate_hz=50, seed=3)
    assert a.status == "SUCCESS" and a.blackboard["/w"] == b.blackboard["/w"]
    assert abs(a.blackboard["/w"] - 0.5) < 1e-6
    assert a.ticks == 26  # t = 0.00 .. 0.50 at 50 Hz


def test_truncated_last_log_line_is_tolerated(tmp_path):
    p = tmp_path / "events.jsonl"
    p.write_text('{"event": "start", "tree": "t"}\n{"event": "status", "no')
    assert read_log(str(p)) == [{"event": "start", "tree": "t"}]
