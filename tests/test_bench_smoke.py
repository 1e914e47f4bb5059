"""Fast version of `vtbt bench tree`: it runs and prints every figure (no speed asserted)."""

from __future__ import annotations

import pytest

from vtbt.bench import tree as bench


def bench_script(name: str):
    """A script under tests/bench/ as a module (they are run as files, not imported as a package)."""
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(name, Path(__file__).parent / "bench" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_bench_prints_all_figures(capsys, monkeypatch):
    monkeypatch.setattr(bench, "compare", _small(bench.compare))
    assert bench.main(["--nodes", "100", "--ticks", "10", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert "ratio" in out and "load + validate" in out and "SnapshotVisitor" in out


def _small(compare):
    def run(kinds, nodes, use_ports, ticks, repeats, logdir):
        return compare(kinds, min(nodes, 120), use_ports, min(ticks, 10), 1, logdir)
    return run


def test_bench_trees_match_in_shape():
    from vtbt.bt.loader import load_tree
    import tempfile, os
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "t.yaml")
        open(p, "w").write(bench.tree_yaml(300, True))
        ours = sum(1 for _ in load_tree(p).build().iterate())
    bare = sum(1 for _ in bench.bare_tree(300, True).iterate())
    assert ours == bare


def test_robot_and_senses_benchmarks_print_their_figures(capsys):
    from vtbt.bench import robot, senses

    assert robot.main(["--ik", "5", "--steps", "20", "--sim-s", "0.5"]) == 0
    assert senses.main(["--frames", "3"]) == 0
    out = capsys.readouterr().out
    for figure in ("IK", "control step (joint", "real-time factor", "tactile frame 240x320", "RGB-D 480x640"):
        assert figure in out


def test_force_tracking_benchmark_prints_its_figure():
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).parent / "bench" / "force_tracking.py"
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "per-step update (Eq. 3 + Eq. 4" in p.stdout and "median" in p.stdout


def test_hanging_walks_bench_checks_its_variants_file(tmp_path, capsys):
    """tests/bench/hanging_walks.py names the file and the variant it cannot use, before any sim."""
    walks = bench_script("hanging_walks")
    bad = tmp_path / "v.yaml"
    for text, said in (("wider: {demo: p.yaml, plane_z: 0.1}\n", "variant 'wider': force_tracking_enclose has no param plane_z"),
                       ("- fixed\n", "expected a mapping of variant name"),
                       ("wider: 3\n", "variant 'wider': expected a mapping of walk params")):
        bad.write_text(text)
        assert walks.main(["--variants", str(bad), "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err
        assert str(bad) in err and said in err, err
        assert not (tmp_path / "out").exists()  # nothing written
    assert walks.load_variants(None, {"method"}) == {"shipped": {}, "fixed": {"method": "fixed"}}
    # --rest: skill node name -> its params, both checked against the tree and the skill
    for text, said in (("again: {walk_9: {reach: 1.1}}\n", "variant 'again': the tree has no skill node named 'walk_9'"),
                       ("again: {walk: {reachh: 1.1}}\n", "node 'walk': force_tracking_enclose has no param reachh"),
                       ("again: {walk: 1.1}\n", "node 'walk': expected a mapping of params")):
        bad.write_text(text)
        assert walks.main(["--rest", "--variants", str(bad), "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err
        assert str(bad) in err and said in err, err
    bad.write_text("again: {walk: {reach: 1.15, plane_y: 0.0}, release: {width_m: 0.05}}\n")
    assert walks.load_variants(str(bad), set(), rest=True)["again"]["walk"]["reach"] == 1.15
    # --grasp-param: a node before the grasp (a decorator's one skill too) and a param its skill has
    for item, said in (("search.grasp_offst=0.005", "tactile_binary_search_grasp has no param grasp_offst"),
                       ("walk.reach=1.1", "no skill node named 'walk' before the grasp"),
                       ("search=1", "expected NODE.PARAM=VALUE")):
        assert walks.main(["--grasp-param", item, "--out", str(tmp_path / "out")]) == 2
        assert said in capsys.readouterr().err
    assert walks.grasp_changes(["search.grasp_offset_m=0.005", "search.force_n=8"]) == {
        "search": {"grasp_offset_m": 0.005, "force_n": 8}}
    assert not (tmp_path / "out").exists()
    # --bench-runs: a bench run's own seed and search line, so not with --seeds or --search-z
    for extra in (["--seeds", "3"], ["--search-z", "0.45"]):
        assert walks.main(["--bench-runs", "3", *extra, "--out", str(tmp_path / "out")]) == 2
        assert "without --seeds or --search-z" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_forked_bench_run_grasps_on_the_bench_runs_search_line():
    """hanging_walks.py --bench-runs K searches where vtbt bench hanging's run K does."""
    from skills.force_tracking_enclose.bench import run_search_dz, tree_for
    from skills.force_tracking_enclose.collect import SEARCH_LINE, _grasp_part, task_tree

    doc = task_tree()
    heights = set()
    for k in range(10):
        dz = run_search_dz(k)
        assert abs(dz) <= 0.02
        bench = tree_for(doc, "tracking", dz)["blackboard"]
        forked = _grasp_part(None, dz)[0]
        assert all(forked[key] == bench[key] for key in SEARCH_LINE if key in bench), k
        heights.add(forked["search_left"][2])
    assert len(heights) == 10 and _grasp_part(None, run_search_dz(3))[0]["search_left"][2] == 0.3975  # run 3: 0.41 - 1.25 cm


def test_hanging_walks_bench_names_each_failure_and_why_also_those_recovered_from():
    """The bench reports where each failure began and why, from the run's status events: also a
    branch the tree recovered from (a fallback's first way), not only what is still failed at the end."""
    from vtbt.testing import Harness

    walks = bench_script("hanging_walks")
    tree = {"tree": "recovers", "root": {"name": "outer", "sequence": [
        {"name": "either", "fallback": [
            {"name": "first_way", "force_failure": {"skill": "log", "name": "say", "params": {"message": "trying"}}},
            {"skill": "log", "name": "second_way", "params": {"message": "recovered"}}]},
        {"name": "check", "condition": "{n} > 1"}]}}
    res = Harness("mock").run_tree(tree, blackboard={"n": 0})
    assert res.status == "FAILURE"
    said = walks.failures(res.events)
    assert said[0] == "first_way (forced failure (say succeeded))", said
    assert len(said) == 2 and said[1].startswith("check ("), said  # the condition's own reason; no 'because' echoes
    # the step under way when the pinch let go: a slip during the walk is reported, the tree's own release is not
    ev = lambda node, to: {"node": f"t/{node}", "to": to}  # noqa: E731
    walk = [ev("seq", "RUNNING"), ev("seq/walk_and_measure", "RUNNING"), ev("seq/walk_and_measure/walk", "RUNNING"),
            ev("seq/walk_and_measure/watch", "RUNNING")]
    assert walks.step_under_way(walk) == "walk_and_measure"
    assert walks.step_under_way(walk + [ev("seq/walk_and_measure/watch", "SUCCESS")]) == "walk"
    done = [ev("seq/walk_and_measure/walk", "SUCCESS"), ev("seq/walk_and_measure/watch", "HALTED"),
            ev("seq/walk_and_measure", "SUCCESS"), ev("seq/release", "RUNNING")]
    assert walks.step_under_way(walk + done) == "release"
    assert walks.step_under_way(res.events) == ""  # all done within one tick
    row = {"seed": 3, "variant": "v", "status": "FAILURE", "failed": [],
           "let_go": {"during": "walk", "released": False, "tcp_xz": [0.41, 0.65]}}
    assert "(slipped out during walk at x 0.410 z 0.650)" in walks.table([row], header=False)
    row["let_go"].update(during="release", released=True)
    assert "slipped" not in walks.table([row], header=False)
    # the tally: per variant the walks that hung and their seeds; a failed grasp has no walk
    rows = [{"seed": 0, "variant": "(grasp)", "status": "SUCCESS"}, {"seed": 0, "variant": "a", "status": "SUCCESS"},
            {"seed": 0, "variant": "b", "status": "FAILURE"}, {"seed": 4, "variant": "(grasp)", "status": "FAILURE"},
            {"seed": 5, "variant": "(grasp)", "status": "SUCCESS"}, {"seed": 5, "variant": "a", "status": "SUCCESS"},
            {"seed": 5, "variant": "b", "status": "ERROR"}]
    assert walks.tally(rows).splitlines() == ["a: 2/2 hung (seeds 0, 5)", "b: 0/2 hung",
                                              "grasp failed (no walk): seeds 4"]


def test_shirt_edges_bench_prints_the_edge_per_height(capsys):
    """tests/bench/shirt_edges.py on one seed: an edge at every height, and its drift over +-2 cm
    wherever both neighbours are inside the range. With the tree's ready pose (0.46) the medium's side
    seam below its shoulder stands still where the search line moves, and the shoulder above runs
    flat; that is the drape the arm's way to that pose leaves (with the ready pose at 0.41 seed 0's
    edge is 0.719 at 0.41 and drifts 24 mm there: docs/hanging.md)."""
    import numpy as np

    edges = bench_script("shirt_edges")
    assert edges.main(["--seeds", "0", "--low", "0.36", "--high", "0.50"]) == 0
    rows = {line.split()[0]: line.split()[1:] for line in capsys.readouterr().out.splitlines()[1:]}
    heights = [float(z) for z in rows["z"][1:]]  # "z (m)" splits in two
    x = dict(zip(heights, map(float, rows["median"])))
    drift = dict(zip(heights, map(float, rows["drift2cm"])))
    assert heights == [round(0.50 - 0.01 * i, 2) for i in range(15)], heights
    assert all(0.62 < x[z] < 0.78 for z in heights), x  # right of the free tip, left of the clamp
    inside = [z for z in heights if 0.38 <= z <= 0.48]
    assert all(0.0 <= drift[z] < 0.06 for z in inside), drift
    assert all(np.isnan(drift[z]) for z in heights if z not in inside), drift  # a neighbour outside the range
    assert 0.65 < x[0.40] < 0.72 and x[0.48] > x[0.40] + 0.02  # the shoulder lies further in than the seam
    assert drift[0.40] < 0.01 < drift[0.46]
    assert edges.main(["--low", "0.5", "--high", "0.4"]) == 2
    assert "must be under" in capsys.readouterr().err


def test_shirt_edges_at_one_height_gives_the_edge_its_depth_and_the_cloth_it_is(capsys):
    """``--at``: the camera's edge (x and depth) beside the scene's leftmost cloth vertex there; on the
    medium at the search line's height they agree within the 3 cm mesh, and it is the side seam."""
    import re

    edges = bench_script("shirt_edges")
    assert edges.main(["--seeds", "0", "--at", "0.41"]) == 0
    line = capsys.readouterr().out.strip()
    m = re.fullmatch(r"medium seed 0: seen x (\S+) y (\S+); the scene's leftmost: the (\w+) at column (\d+), row (\d+), "
                     r"x (\S+) y (\S+)", line)
    assert m, line
    seen_x, seen_y, layer, column, _, x, y = m.groups()
    assert abs(float(seen_x) - float(x)) < 0.01 and abs(float(seen_y) - float(y)) < 0.015, line
    assert layer == "seam" and column == "0" and float(seen_y) < -0.02, line  # in front of the hanger plane


def test_hanging_walks_says_what_the_pinch_holds():
    """The grasp line names the cloth held (layer, column, row) and the collar's end's distance,
    read from the shirt's own mesh: on the shirt as built, a grasp at its left shoulder corner holds
    the seam vertex (0, 0), three columns from the collar's left end."""
    import numpy as np

    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.backends.mujoco.garments import SHIRTS, Hanger, shirt_mesh

    walks = bench_script("hanging_walks")
    station = MujocoBackend(robot="robots/tshirt_hanging/setup.yaml").model
    mesh = shirt_mesh(SHIRTS["medium"], Hanger())
    corner = mesh.points[mesh.vertex(0, 0)]
    grasp = corner + [0.0, 0.0, -0.002]
    held = walks.held_part(station, mesh.points, grasp)
    assert held["nearest"][0] == ["s", 0, 0, 0.2]
    to_collar = 100 * np.linalg.norm(mesh.points[mesh.vertex(SHIRTS["medium"].neck[0], 0)] - grasp)
    assert held["collar_end_cm"] == pytest.approx(to_collar, abs=0.05) and to_collar > 3 * 3.33
    assert f"holds the seam at column 0, row 0 (0.2 cm), the collar's end {to_collar:.1f} cm away" in walks.held_text(held)
    lower = walks.held_part(station, mesh.points, mesh.points[mesh.vertex(4, 6, "b")])
    assert lower["nearest"][0][:3] == ["b", 4, 6] and lower["collar_end_cm"] > 15.0
    table = MujocoBackend(robot="robots/gen3_table/setup.yaml").model
    assert walks.held_part(table, mesh.points, corner) == {}  # a station without a shirt


def test_eq3_prediction_bench_scores_the_corrected_field_against_the_uncorrected(tmp_path, capsys):
    """tests/bench/eq3_prediction.py on kept fixed walks whose readings are exact affine distortions
    of N_o along the demonstration's path (the paper's premise), one of them mirrored: the paper's
    Eq. 3 predicts them (to the fit's numerics), N_o does not, and the mirrored walk's fits are
    counted; a bad variant is named before anything runs."""
    import json

    import numpy as np

    import skills  # noqa: F401
    from skills.force_tracking_enclose.collect import task_tree, walk_node
    from skills.force_tracking_enclose.demo import read_demo
    from skills.force_tracking_enclose.train import load_field

    params = walk_node(task_tree())["params"]
    X_d, _, _ = read_demo(params["demo"])
    F = load_field(params["field"]).numpy(X_d) @ np.array([[1.6, 0.2], [-0.1, 1.3]]).T + [0.8, -0.5]
    grasp = [0.70, -0.03, 0.41]
    walk = {"x_grasp": grasp, "trajectory": (X_d + [grasp[0], grasp[2]]).tolist(), "forces": F.tolist()}
    (tmp_path / "medium_fixed_0.json").write_text(json.dumps({"key": "-", "result": walk}))
    mirrored = {**walk, "forces": (load_field(params["field"]).numpy(X_d) @ np.diag([1.4, -1.2]).T).tolist()}
    (tmp_path / "medium_fixed_1.json").write_text(json.dumps({"key": "-", "result": mirrored}))  # det A < 0
    script = bench_script("eq3_prediction")
    assert script.main(["--shirts", "medium", "--runs", str(tmp_path),
                        "--variant", "paper:forget=1,prior_points=0,min_force_px=0.2,fit_informative_only=0"]) == 0
    out = capsys.readouterr().out
    print(out)
    paper = next(line for line in out.splitlines() if line.strip().startswith("paper")).split()
    nt, no = (float(paper[i].split("/")[0]) for i in (2, 4))
    assert nt < 0.01 and no > 0.3
    flipped, fitted = map(int, paper[paper.index("mirrored") + 2].split("/"))
    assert 0 < flipped < fitted  # the mirrored walk's fits, not the other's
    with pytest.raises(SystemExit):
        script.main(["--runs", str(tmp_path), "--variant", "typo:forgett=1"])
    assert "no such walk param ['forgett']" in capsys.readouterr().err


def test_hanging_walks_trace_names_what_of_the_robot_presses_on_the_hanger():
    """--trace's contact log: a finger resting on the hanger's arm is named with its weight; a
    contact that does not touch the hanger (the palm on the floor) is left out."""
    import mujoco

    walks = bench_script("hanging_walks")
    xml = """<mujoco><option timestep="0.002"/><worldbody>
      <geom name="hanger_left" type="capsule" fromto="-0.2 0 0.3 0.2 0 0.3" size="0.005"/>
      <geom name="floor" type="plane" size="1 1 0.1"/>
      <body name="finger" pos="0 0 0.33"><freejoint/>
        <geom name="robot/right_finger_link" type="box" size="0.02 0.02 0.012" mass="1"/></body>
      <body name="palm" pos="0.5 0 0.1"><freejoint/>
        <geom name="robot/palm" type="box" size="0.02 0.02 0.1" mass="1"/></body>
    </worldbody></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    for _ in range(500):
        mujoco.mj_step(model, data)
    touches = walks.robot_on_hanger(model, data)
    assert {tuple(t[:2]) for t in touches} == {("robot/right_finger_link", "hanger_left")}, touches  # the box's contact points
    assert sum(t[2] for t in touches) == pytest.approx(9.81, rel=0.05)  # the finger's 1 kg, at rest on the wire


def test_collar_passage_tells_a_shirt_draped_on_the_free_arm_from_one_hanging_below_it(tmp_path, capsys):
    """tests/bench/collar_passage.py on a two-frame trace: the shirt as built, draped on both
    arms (the free arm inside, the neckline's left end on it, the front edge 1.2 cm in front of it
    and the back edge 1.2 cm behind), then as settled for the task (its left half below the free
    arm: short, nothing on it). A trace is read as the shirt it names; one walked on another shirt
    than --shirt says is refused."""
    import mujoco
    import numpy as np

    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.backends.mujoco.garments import SHIRTS, Hanger, shirt_mesh

    passage = bench_script("collar_passage")
    draped = shirt_mesh(SHIRTS["medium"], Hanger()).points
    b = MujocoBackend(robot="robots/tshirt_hanging/setup.yaml")
    m, d = b.model, b.data
    d.qpos[:] = np.load("robots/tshirt_hanging/start_medium.npz")["qpos"]
    mujoco.mj_forward(m, d)
    f = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_FLEX, "shirt")
    settled = d.flexvert_xpos[m.flex_vertadr[f]: m.flex_vertadr[f] + m.flex_vertnum[f]].copy()

    on = passage.passage(draped, "medium")
    assert on["inside"] == 1.0 and on["passes"] == "inside"
    assert on["front_y"] == pytest.approx(-0.012, abs=1e-6) and on["back_y"] == pytest.approx(0.012, abs=1e-6)
    assert ("s", 3, 0) in [n for n, _ in on["collar_on_arm"]]  # the collar's left end, on the free arm
    below = passage.passage(settled, "medium")
    assert below["inside"] == 0.0 and below["passes"] == "short" and below["margin_m"] < -0.15
    assert below["collar_on_arm"] == []

    trace = tmp_path / "s0_x.npz"
    np.savez(trace, t=np.array([0.0, 1.0]), V=np.stack([draped, settled]), tcp=np.zeros((2, 3)), shirt=np.array("medium"))
    assert passage.main([str(trace)]) == 0
    rows = capsys.readouterr().out.splitlines()[1:]
    assert rows[0].split()[1:4] == [f"{100 * on['margin_m']:+.1f}cm", "1.00", "inside"] and "s30 " in rows[0]
    assert rows[1].split()[2:4] == ["0.00", "short"] and rows[1].endswith(" -")
    assert passage.main([str(trace), "--shirt", "stiff_large"]) == 2
    assert "walked on medium, not stiff_large" in capsys.readouterr().err
    np.savez(trace, t=np.array([0.0]), V=draped[None])  # an older trace: no shirt named
    assert passage.main([str(trace)]) == 2 and "names no shirt: pass --shirt" in capsys.readouterr().err
    assert passage.main([str(trace), "--shirt", "medium"]) == 0
