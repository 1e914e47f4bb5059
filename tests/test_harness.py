"""The one-skill harness, as a skill author uses it."""

from __future__ import annotations

import numpy as np
import pytest

from vtbt.errors import PortError, VtbtError


def test_wait_on_the_mujoco_clock(vtbt_harness):
    res = vtbt_harness.run_skill("wait", params={"duration_s": 0.3}, backend="mujoco")
    assert res.status == "SUCCESS"
    assert res.outputs["waited_s"] == pytest.approx(0.3, abs=1e-6)
    assert res.statuses("wait") == ["RUNNING", "SUCCESS"]


def test_inputs_and_outputs_by_port(vtbt_harness):
    res = vtbt_harness.run_skill("increment", params={"by": 2}, inputs={"value": 40})
    assert res.status == "SUCCESS" and res.outputs == {"result": 42}
    res = vtbt_harness.run_skill("increment", params={"limit": 3}, inputs={"value": 3})
    assert res.status == "FAILURE" and "above the limit 3" in res.reason


def test_array_inputs_pass_through(vtbt_harness):
    v = np.array([0.1, 0.2, 0.3])
    res = vtbt_harness.run_skill("copy_value", inputs={"source": v})
    assert res.outputs["target"] is v


def test_bad_harness_calls_are_clear(vtbt_harness):
    with pytest.raises(VtbtError, match="no input"):
        vtbt_harness.run_skill("increment", inputs={"valu": 1})
    with pytest.raises(VtbtError, match="unknown skill"):
        vtbt_harness.run_skill("nope")


def test_output_type_is_checked_at_write(vtbt_harness):
    res = vtbt_harness.run_tree({"tree": "t", "root": {
        "skill": "increment", "inputs": {"value": "{v}"}, "outputs": {"result": "{r}"}}}, blackboard={"v": 1.5})
    assert res.status == "ERROR" and "output 'result' is int" in res.reason
    assert PortError  # the error class skills raise
