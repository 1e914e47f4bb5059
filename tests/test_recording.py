"""Recording a MuJoCo run and replaying it: same files a user can open, same perception outputs."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from vtbt.backends.mujoco.backend import MujocoBackend
from vtbt.backends.replay import ReplayBackend
from vtbt.bt.loader import load_tree
from vtbt.runtime.runner import read_log, run

CLOTH = str(Path(__file__).parent / "robots" / "cloth_pinch")
OUTS = ["ssim", "contact", "contact_fraction", "edge_found", "edge_offset_m", "edge_angle_deg"]
EDGE = {"skill": "tactile_edge", "inputs": {"reference": "{empty}"}, "outputs": {k: "{%s}" % k for k in OUTS}}


def feel_edge_tree():
    down = {"rpy_deg": [0, 90, 0]}  # tool along +x, fingers along y
    return {"tree": "feel_cloth_edge", "tick_hz": 50, "root": {"sequence": [
        {"skill": "open_gripper"},
        {"skill": "tactile_snapshot", "outputs": {"image": "{empty}"}},
        {"skill": "move_to_pose", "inputs": {"position": [0.545, 0.0, 0.42], **down}},
        {"skill": "move_to_pose", "params": {"linear": True, "speed_m_s": 0.05},
         "inputs": {"position": [0.645, 0.0, 0.42], **down}},
        {"skill": "close_gripper", "params": {"force_n": 10.0, "speed_m_s": 0.03, "expect_object": False}},
        {"skill": "wait", "params": {"duration_s": 0.4}},
        EDGE,
    ]}}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    import yaml

    d = tmp_path_factory.mktemp("rec")
    (d / "tree.yaml").write_text(yaml.safe_dump(feel_edge_tree()))
    res = run(load_tree(str(d / "tree.yaml")), MujocoBackend(robot=CLOTH), log_dir=str(d / "run"), record=True, seed=0)
    assert res.status == "SUCCESS", (res.failed_node, res.reason)
    return d / "run", res


def test_recording_holds_every_stream_in_plain_files(recorded):
    root, res = recorded
    meta = json.loads((root / "meta.json").read_text())
    assert meta["format"] == "vtbt-recording/1"
    assert meta["parts"] == {"arm": "arm", "gripper": "gripper", "left_pad": "tactile", "right_pad": "tactile",
                             "front": "camera"}
    states = [json.loads(x) for x in (root / "state.jsonl").read_text().splitlines()]
    assert len(states) == res.ticks and len(states[0]["parts"]["arm"]["q"]) == 7
    cmds = [json.loads(x) for x in (root / "commands.jsonl").read_text().splitlines()]
    # the last: the runner tells the robot to stop when the run ends
    assert [c["command"] for c in cmds] == ["open", "move_joints", "move_linear", "grasp", "stop"]
    index = [json.loads(x) for x in (root / "streams" / "left_pad" / "index.jsonl").read_text().splitlines()]
    stamps = [r["t"] for r in index]
    assert all(b - a >= 1 / 30 - 1e-9 for a, b in zip(stamps, stamps[1:]))  # the pad's own 30 Hz
    img = cv2.imread(str(root / "streams" / "left_pad" / index[-1]["image"]))
    assert img.shape == (240, 320, 3)
    assert index[-1]["contact"] and index[-1]["normal_force_n"] > 1.0
    assert read_log(str(root))[-1]["status"] == "SUCCESS"
    assert not list(root.rglob(".*.tmp"))  # no half-written file


def test_replay_gives_the_same_perception_outputs(recorded, tmp_path):
    import yaml

    root, res = recorded
    events = read_log(str(root))
    t = {e["node"].rsplit("/", 1)[-1]: e["sim_s"] for e in events if e.get("event") == "status" and e["to"] == "SUCCESS"}
    t_snap, t_edge = t["tactile_snapshot"], t["tactile_edge"]
    replay = {"tree": "replay_edge", "tick_hz": 50, "root": {"sequence": [
        {"skill": "wait", "params": {"duration_s": t_snap}, "name": "until_snapshot"},
        {"skill": "tactile_snapshot", "outputs": {"image": "{empty}"}},
        {"skill": "wait", "params": {"duration_s": round(t_edge - t_snap, 6)}, "name": "until_edge"},
        EDGE]}}
    (tmp_path / "replay.yaml").write_text(yaml.safe_dump(replay))
    rep = run(load_tree(str(tmp_path / "replay.yaml")), ReplayBackend(recording=str(root)))
    assert rep.status == "SUCCESS", rep.reason
    for k in OUTS:
        assert rep.blackboard[f"/{k}"] == res.blackboard[f"/{k}"], k
    assert res.blackboard["/edge_found"] and res.blackboard["/ssim"] < 0.8
    assert np.array_equal(rep.blackboard["/empty"], res.blackboard["/empty"])


def test_replay_refuses_to_move(recorded, vtbt_harness):
    root, _ = recorded
    res = vtbt_harness.run_skill("move_joints", inputs={"q": [0.0] * 7}, backend=ReplayBackend(recording=str(root)))
    assert res.status == "FAILURE" and "replayed from a recording" in res.reason


def test_show_sensors_writes_a_contact_sheet(recorded, tmp_path):
    import subprocess
    import sys

    root, _ = recorded
    out = tmp_path / "sheet.png"
    p = subprocess.run([sys.executable, "-m", "vtbt.cli", "show-sensors", str(root), "-o", str(out), "--moments", "3"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    img = cv2.imread(str(out))
    assert img.shape[0] == 3 * 240 and img.shape[1] >= 2 * 320 + 2 * 320  # three moments: camera, depth, both pads
    assert not list(tmp_path.glob("*.tmp-*"))
    p = subprocess.run([sys.executable, "-m", "vtbt.cli", "show-sensors", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 2 and "not a recording" in p.stderr
