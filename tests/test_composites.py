"""Composite and decorator semantics (BehaviorTree.CPP meanings), as tick tables on the mock clock.

Tick tables: each row is one tick; letters are the statuses a node returned (R running,
S success, F failure). The mock backend advances 0.1 s per tick at 10 Hz.
"""

from __future__ import annotations

from conftest import CALLS


def leaf(name, script):
    return {"skill": "scripted", "name": name, "params": {"script": script}}


def run(h, root, **kw):
    return h.run_tree({"tree": "t", "root": root}, rate_hz=10, **kw)


def test_sequence_resumes_running_child_without_reticking_earlier(vtbt_harness):
    # 1. a:S b:R   2. b:R   3. b:S  -> SUCCESS; a ticked once
    res = run(vtbt_harness, {"sequence": [leaf("a", "S"), leaf("b", "RRS")]})
    assert res.status == "SUCCESS"
    assert CALLS["a"].count("update:S") == 1
    assert CALLS["b"] == ["init", "update:R", "update:R", "update:S", "term:SUCCESS"]


def test_reactive_sequence_reticks_from_first_child_and_halts_running_one(vtbt_harness):
    # guard: S S F ; work: R R (halted on tick 3)
    guard = {**leaf("guard", "SSF"), "params": {"script": "SSF", "across": True}}
    res = run(vtbt_harness, {"reactive_sequence": [guard, leaf("work", "R")]})
    assert res.status == "FAILURE"
    assert res.failed_node == "t/reactive_sequence/guard"
    assert "scripted failure" in res.reason
    # guard restarts every tick (it finishes each time), work is halted once
    assert CALLS["guard"].count("init") == 3
    assert CALLS["work"] == ["init", "update:R", "update:R", "term:INVALID"]
    assert "HALTED" in res.statuses("reactive_sequence/work")


def test_fallback_resumes_running_child(vtbt_harness):
    res = run(vtbt_harness, {"fallback": [leaf("first", "F"), leaf("second", "RRS")]})
    assert res.status == "SUCCESS"
    assert CALLS["first"].count("update:F") == 1  # not re-ticked while second runs


def test_reactive_fallback_rechecks_higher_priority_each_tick(vtbt_harness):
    # first: F F S -> on tick 3 it succeeds and second (running) is halted
    res = run(vtbt_harness, {"reactive_fallback": [leaf("first", "F"), leaf("second", "R")]}, max_time_s=0.25)
    assert res.status == "HALTED"  # second runs forever, first keeps failing
    assert CALLS["first"].count("update:F") == 3
    CALLS.clear()
    res = run(vtbt_harness, {"reactive_fallback": [
        {"condition": "{ready}", "name": "ready_check"}, leaf("second", "R")]}, blackboard={"ready": False},
        max_time_s=0.25)
    assert res.status == "HALTED"


def test_parallel_all_and_one(vtbt_harness):
    res = run(vtbt_harness, {"parallel": [leaf("a", "RS"), leaf("b", "RRRS")], "success": "all"})
    assert res.status == "SUCCESS" and res.ticks == 4
    CALLS.clear()
    res = run(vtbt_harness, {"parallel": [leaf("a", "RS"), leaf("b", "R")], "success": "one"})
    assert res.status == "SUCCESS" and res.ticks == 2
    assert CALLS["b"][-1] == "term:INVALID"  # the still-running child is halted
    CALLS.clear()
    res = run(vtbt_harness, {"parallel": [leaf("a", "RF"), leaf("b", "R")]})
    assert res.status == "FAILURE" and res.failed_node == "t/parallel/a"


def test_parallel_terminates_each_running_child_once(vtbt_harness):
    res = run(vtbt_harness, {"parallel": [leaf("a", "R"), leaf("b", "R"), leaf("c", "RRF")]})
    assert res.status == "FAILURE"
    for name in ("a", "b"):
        assert CALLS[name].count("term:INVALID") == 1, CALLS[name]


def test_retry_gives_up_after_attempts(vtbt_harness):
    res = run(vtbt_harness, {"retry": leaf("flaky", "F"), "attempts": 3})
    assert res.status == "FAILURE"
    assert CALLS["flaky"].count("init") == 3
    assert res.failed_node == "t/retry/flaky"


def test_retry_succeeds_when_a_later_attempt_does(vtbt_harness):
    # attempts fail until the blackboard says otherwise: increment a counter, check it
    root = {"retry": {"sequence": [
        {"skill": "increment", "inputs": {"value": "{n}"}, "outputs": {"result": "{n}"}},
        {"condition": "{n} >= 3"}]}, "attempts": 5}
    res = vtbt_harness.run_tree({"tree": "t", "blackboard": {"n": 0}, "root": root}, rate_hz=10)
    assert res.status == "SUCCESS" and res.outputs["n"] == 3


def test_repeat_counts_successes_and_stops_on_failure(vtbt_harness):
    res = run(vtbt_harness, {"repeat": leaf("step", "RS"), "times": 3})
    assert res.status == "SUCCESS" and CALLS["step"].count("init") == 3
    CALLS.clear()
    res = run(vtbt_harness, {"repeat": leaf("step", "F"), "times": 3})
    assert res.status == "FAILURE" and CALLS["step"].count("init") == 1


def test_timeout_uses_the_robot_clock_and_halts_the_child(vtbt_harness):
    res = run(vtbt_harness, {"timeout": leaf("slow", "R"), "seconds": 0.5})
    assert res.status == "FAILURE"
    assert res.failed_node == "t/timeout"
    assert "timed out after 0.5 s" in res.reason
    assert abs(res.sim_s - 0.5) < 1e-9  # lockstep: exactly 5 ticks of 0.1 s
    assert CALLS["slow"].count("term:INVALID") == 1
    CALLS.clear()
    res = run(vtbt_harness, {"timeout": leaf("quick", "RRS"), "seconds": 0.5})
    assert res.status == "SUCCESS"


def test_inverter_and_forced_results(vtbt_harness):
    assert run(vtbt_harness, {"inverter": leaf("x", "F")}).status == "SUCCESS"
    res = run(vtbt_harness, {"inverter": leaf("x", "S")})
    assert res.status == "FAILURE" and res.failed_node == "t/inverter" and "x succeeded" in res.reason
    assert run(vtbt_harness, {"force_success": leaf("x", "RF")}).status == "SUCCESS"
    res = run(vtbt_harness, {"force_failure": leaf("x", "RS")})
    assert res.status == "FAILURE" and "forced failure" in res.reason
    res = run(vtbt_harness, {"force_failure": leaf("x", "F")})
    assert res.failed_node == "t/force_failure/x"  # the child's own failure stays the cause


def test_rate_limit_ticks_child_at_most_hz(vtbt_harness):
    # tree at 10 Hz, child limited to 2 Hz: over 1 s of RUNNING the child is ticked 2-3 times
    res = run(vtbt_harness, {"rate_limit": leaf("poll", "R"), "hz": 2}, max_time_s=1.0)
    assert res.status == "HALTED"
    assert res.ticks == 11
    assert CALLS["poll"].count("update:R") == 3  # t = 0.0, 0.5, 1.0


def test_run_once_keeps_its_first_result(vtbt_harness):
    root = {"repeat": {"sequence": [{"run_once": leaf("setup", "S")}, leaf("body", "S")]}, "times": 3}
    res = run(vtbt_harness, root)
    assert res.status == "SUCCESS"
    assert CALLS["setup"].count("init") == 1
    assert CALLS["body"].count("init") == 3


def test_condition_reason_shows_the_values(vtbt_harness):
    res = vtbt_harness.run_tree({"tree": "t", "root": {"condition": "{force_n} < 5.0 and not {slipping}"}},
                                blackboard={"force_n": 7.5, "slipping": False})
    assert res.status == "FAILURE"
    assert "force_n=7.5" in res.reason and "slipping=False" in res.reason


def test_set_writes_typed_constants(vtbt_harness):
    res = vtbt_harness.run_tree({"tree": "t", "root": {"sequence": [
        {"set": {"target": [0.1, 0.2, 0.3], "mode": "auto"}},
        {"condition": "{mode} == 'auto' and {target}[2] > 0.25"}]}})
    assert res.status == "SUCCESS"
    assert res.outputs["target"] == [0.1, 0.2, 0.3]
