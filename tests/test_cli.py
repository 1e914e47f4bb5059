"""The vtbt command as a user types it: clear messages, exit statuses, no tracebacks."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parent.parent


def vtbt(*args, cwd=ROOT):
    p = subprocess.run([sys.executable, "-m", "vtbt.cli", *args], cwd=cwd, capture_output=True, text=True,
                       timeout=300, env={**__import__("os").environ, "MUJOCO_GL": "egl"})
    assert "Traceback" not in p.stdout + p.stderr, p.stdout + p.stderr
    return p


def test_skills_palette_and_one_skill():
    p = vtbt("skills")
    assert p.returncode == 0
    for name in ("wait", "log", "increment", "copy_value"):
        assert name in p.stdout
    p = vtbt("skills", "wait")
    assert "duration_s" in p.stdout and "float" in p.stdout and "waited_s" in p.stdout
    p = vtbt("skills", "wiat")
    assert p.returncode == 2 and "did you mean 'wait'" in p.stderr


def test_run_demo_on_mujoco_and_read_its_log(tmp_path):
    p = vtbt("run", "trees/demo.yaml", "--record", str(tmp_path / "r"))
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.startswith("SUCCESS")
    p = vtbt("log", str(tmp_path / "r"))
    assert p.returncode == 0
    assert "timed out after 0.4 s" in p.stdout and "=> SUCCESS" in p.stdout


def test_run_reports_validation_errors_and_runs_nothing(tmp_path):
    p = vtbt("run", "tests/malformed/40_several_errors.yaml", "--record", str(tmp_path / "r"))
    assert p.returncode == 2
    assert "tests/malformed/40_several_errors.yaml:7:14" in p.stderr and "nothing was run" in p.stderr
    assert not (tmp_path / "r").exists()


def test_failure_exit_status_and_reason(tmp_path):
    (tmp_path / "t.yaml").write_text('tree: t\nblackboard: {n: 3}\nroot: {condition: "{n} < 2"}\n')
    p = vtbt("run", str(tmp_path / "t.yaml"), "--backend", "mock", "--record", str(tmp_path / "r"))
    assert p.returncode == 1
    assert "failed: t/condition: condition '{n} < 2' was false (n=3)" in p.stdout


def test_set_and_bad_arguments(tmp_path):
    (tmp_path / "t.yaml").write_text('tree: t\nports: {inputs: {n: int}}\nroot: {condition: "{n} < 2"}\n')
    p = vtbt("run", str(tmp_path / "t.yaml"), "--backend", "mock", "--set", "n=1", "--record", str(tmp_path / "r"))
    assert p.returncode == 0
    p = vtbt("run", str(tmp_path / "t.yaml"), "--backend", "mock", "--record", str(tmp_path / "r2"))
    assert p.returncode == 2 and "needs input(s) n" in p.stderr
    p = vtbt("run", str(tmp_path / "t.yaml"), "--backend", "nope")
    assert p.returncode == 2 and "unknown backend 'nope'" in p.stderr
    p = vtbt("validate", "no/such/dir")
    assert p.returncode == 2 and "no such file" in p.stderr
    p = vtbt("log", str(tmp_path / "missing"))
    assert p.returncode == 2 and "no event log" in p.stderr


def test_show_ascii_and_dot():
    p = vtbt("show", "trees/demo.yaml")
    assert p.returncode == 0 and "[?] quick_or_patient (fallback)" in p.stdout
    p = vtbt("show", "trees/demo.yaml", "--format", "dot")
    assert p.stdout.startswith('digraph "demo"') and "->" in p.stdout


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' not installed")
def test_show_svg_and_png(tmp_path):
    p = vtbt("show", "trees/demo.yaml", "--format", "svg", "-o", str(tmp_path / "demo.svg"))
    assert p.returncode == 0 and (tmp_path / "demo.svg").read_text().lstrip().startswith("<?xml")
    p = vtbt("show", "trees/demo.yaml", "--format", "png", "-o", str(tmp_path / "demo.png"))
    assert (tmp_path / "demo.png").read_bytes()[:4] == b"\x89PNG"
    assert list(tmp_path.glob(".vtbt-*")) == []  # no temporary left behind


def test_run_writes_the_trees_outputs(tmp_path):
    import json

    (tmp_path / "t.yaml").write_text("tree: t\nblackboard: {n: 1}\nroot:\n  sequence:\n"
                                     "    - skill: increment\n      inputs: {value: \"{n}\"}\n      outputs: {result: \"{m}\"}\n")
    out = tmp_path / "o.json"
    p = vtbt("run", str(tmp_path / "t.yaml"), "--backend", "mock", "--record", str(tmp_path / "r"), "--outputs", str(out))
    assert p.returncode == 0, p.stderr
    got = json.loads(out.read_text())
    assert got["n"] == 1 and got["m"] == 2


def test_outputs_keep_a_camera_frame_whole_beside_the_json(tmp_path):
    import json

    import numpy as np

    from vtbt.robot.messages import CameraFrame
    from vtbt.runtime.outputs import write_outputs

    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 255, (48, 64, 3), dtype=np.uint8)
    depth = rng.random((48, 64)).astype(np.float32)
    frame = CameraFrame(1.5, rgb, depth, np.eye(3), np.eye(4), objects={3: "hanger"},
                        regions={"collar": depth > 0.5})
    written = write_outputs(tmp_path / "o.json", {"bare_view": frame, "margin": np.float64(-0.01), "n": 2})
    assert written == [tmp_path / "o.json", tmp_path / "o.npz"]
    got = json.loads((tmp_path / "o.json").read_text())
    assert got["margin"] == -0.01 and got["n"] == 2
    view = got["bare_view"]
    assert view["type"] == "CameraFrame" and view["stamp_s"] == 1.5 and view["objects"] == {"3": "hanger"}
    assert view["K"] == np.eye(3).tolist()  # small arrays stay in the JSON
    arrays = np.load(tmp_path / view["rgb"]["npz"])
    assert view["rgb"]["shape"] == [48, 64, 3] and np.array_equal(arrays[view["rgb"]["key"]], rgb)
    assert np.array_equal(arrays[view["depth_m"]["key"]], depth)
    assert np.array_equal(arrays[view["regions"]["collar"]["key"]], depth > 0.5)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.json", "o.npz"]  # no temporary left


def test_runs_started_in_the_same_second_get_their_own_log_folders(tmp_path):
    from vtbt.cli import _fresh_log_dir

    base = str(tmp_path / "runs" / "tree-20261217-030433")
    dirs = [_fresh_log_dir(base) for _ in range(3)]
    assert dirs == [base, base + "-2", base + "-3"]
    assert all(Path(d).is_dir() for d in dirs)


SEARCH = "{x_left: [0.58, -0.03, 0.46], x_right: [0.74, -0.03, 0.46]}"


@pytest.mark.parametrize("skill, params, inputs", [
    ("cloth_held", "{pads: [left_pad], locks: [cloth_lock]}", "{}"),
    ("tactile_binary_search_grasp", "{}", SEARCH),
    ("force_tracking_enclose", "{demo: skills/force_tracking_enclose/data/demo_medium.npz, method: fixed}",
     "{x_grasp: [0.74, -0.03, 0.46]}"),
    ("mask_rcnn_grasp", "{}", "{}"),
    ("move_to_pose", "{}", "{position: [0.5, 0.0, 0.5]}"),
])
def test_a_skill_that_needs_a_robot_says_how_to_give_it_one(tmp_path, skill, params, inputs):
    (tmp_path / "t.yaml").write_text(f"tree: t\nroot: {{skill: {skill}, params: {params}, inputs: {inputs}}}\n")
    p = vtbt("run", str(tmp_path / "t.yaml"), "--record", str(tmp_path / "r"))
    assert p.returncode == 2, p.stdout + p.stderr
    assert f"skill '{skill}' needs a robot: run with --robot or set 'robot:' in the tree" in p.stderr
