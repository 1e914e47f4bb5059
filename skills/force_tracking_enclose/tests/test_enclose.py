"""The enclose skill in MuJoCo physics, on an elastic strip pulled by the gripper: the nominal
trajectory is walked as given, the force limit stops it, and Algorithm 2 (a field learned on one
strip, corrected online) tracks a demonstration's force on a stiffer strip better than the nominal
trajectory does - the paper's Fig. 10 in miniature."""

from __future__ import annotations

import numpy as np
import py_trees
import pytest

from skills.force_tracking_enclose.model import train_field
from skills.force_tracking_enclose.train import save_field

from pathlib import Path

ROBOT = Path(__file__).resolve().parents[3] / "robots" / "kinova_gen3_2f140"
UP = [0.0, 0.0, 0.0]  # tool pointing up: the fingers straddle the hanging strip
GRASP = [0.72, 0.0, 0.482]  # 1.2 cm above the strip's bottom edge


def strip_setup(folder: Path, young: float, slip_friction: float | None = None) -> str:
    folder.mkdir(parents=True, exist_ok=True)
    slip = "" if slip_friction is None else (f", slip_friction: {slip_friction:g},\n               "
                                             "fingers: [kinova_gen3_2f140/left_finger, kinova_gen3_2f140/right_finger]")
    (folder / "scene.xml").write_text(f"""<mujoco model="strip_pull">
  <option timestep="0.002" integrator="discrete" solver="CG" tolerance="1e-6" cone="elliptic" impratio="10"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.05"/>
    <site name="arm_mount" pos="0.35 -0.4 0.1"/>
    <flexcomp name="shirt" type="grid" dim="2" count="4 9 1" spacing="0.02 0.02 0.02" pos="0.72 0 0.55"
              euler="90 0 0" radius="0.002" mass="0.02">
      <contact condim="4" friction="0.8 0.01 0.001" selfcollide="none" solref="0.004 1"/>
      <elasticity young="{young:g}" poisson="0.3" thickness="1e-3" elastic2d="both" damping="0.02"/>
      <pin id="8 17 26 35"/>
    </flexcomp>
  </worldbody>
  <equality>
    <connect name="grasp_lock" body1="kinova_gen3_2f140/left_finger" body2="shirt_0" anchor="0 0 0" active="false"/>
  </equality>
</mujoco>""")
    (folder / "setup.yaml").write_text(f"""name: strip_pull
scene: scene.xml
control_hz: 500
robots:
  - {{robot: {ROBOT}, mount: arm_mount}}
parts:
  cloth_lock: {{type: cloth_lock, flex: shirt, pads: [kinova_gen3_2f140/left_pad, kinova_gen3_2f140/right_pad],
               body: kinova_gen3_2f140/left_finger, equality: grasp_lock, min_force_n: 0.1, check_hz: 500,
               release_gap_m: 0.004{slip}}}
""")
    return str(folder)


def grasp_then(step: dict, grip_n: float = 10.0) -> dict:
    """A tree: come in from below-left, pinch the strip's bottom with ``grip_n``, then ``step``."""
    return {"tree": "strip", "blackboard": {"grasp": GRASP, "up": UP}, "root": {"sequence": [
        {"skill": "move_to_pose", "inputs": {"position": [0.60, -0.15, 0.30], "rpy_deg": UP}},
        {"skill": "move_to_pose", "params": {"linear": True},
         "inputs": {"position": "{grasp}", "rpy_deg": UP, "offset": [-0.06, 0, 0]}},
        {"skill": "move_to_pose", "params": {"linear": True, "speed_m_s": 0.05},
         "inputs": {"position": "{grasp}", "rpy_deg": UP}},
        {"skill": "close_gripper", "params": {"force_n": grip_n, "expect_object": False}},
        {"skill": "cloth_held", "params": {"pads": ["left_pad", "right_pad"], "locks": ["cloth_lock"],
                                           "hold_s": 0.2}},
        step]}}

PATH = "step_m: 0.01\nwaypoints_m: [[0, 0], [-0.05, -0.07]]\n"  # down and left: the strip stretches


def enclose(method: str, demo: str, **params) -> dict:
    params.setdefault("force_limit_px", 25.0)  # the stiffer strip pulls ~11 px on the nominal path; markers saturate at 30
    return {"skill": "force_tracking_enclose", "params": {"method": method, "demo": demo, **params},
            "inputs": {"x_grasp": "{grasp}"},
            "outputs": {"trajectory": "{trajectory}", "forces": "{forces}", "peak_force_px": "{peak}",
                        "peak_shear_n": "{peak_n}", "forces_n": "{forces_n}", "stopped_by": "{stopped_by}"}}


def test_fixed_walks_the_demonstration_and_feels_the_stretch(tmp_path, vtbt_harness):
    (tmp_path / "path.yaml").write_text(PATH)
    res = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"))),
                                robot=strip_setup(tmp_path / "s", 2e5), max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    traj, F = np.array(res.outputs["trajectory"]), np.array(res.outputs["forces"])
    from skills.force_tracking_enclose.demo import load_demo

    X_d, _ = load_demo(str(tmp_path / "path.yaml"))
    assert np.abs(traj - (np.array(GRASP)[[0, 2]] + X_d)).max() < 0.003  # where it was told to go
    mag = np.linalg.norm(F, axis=1)
    assert mag[-1] > mag[0] + 2.0 and np.corrcoef(np.arange(len(mag)), mag)[0, 1] > 0.9  # stretch is felt
    assert res.outputs["stopped_by"] == "end"


@pytest.mark.parametrize("offset, reach", [([0.01, -0.01], 1.0), ([0.0, 0.0], 1.4)])
def test_fixed_with_an_offset_or_reach_walks_the_moved_path(offset, reach, tmp_path, vtbt_harness):
    """How dataset D is collected (the demonstration's path shifted as the tracker would shift it),
    and a walk again that draws the shirt further out (the path stretched along x from the grasp)."""
    (tmp_path / "path.yaml").write_text(PATH)
    res = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"), offset_m=offset,
                                                   reach=reach)),
                                robot=strip_setup(tmp_path / "s", 2e5), max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    from skills.force_tracking_enclose.demo import load_demo

    X_d, _ = load_demo(str(tmp_path / "path.yaml"))
    traj = np.array(res.outputs["trajectory"])
    assert np.abs(traj - (np.array(GRASP)[[0, 2]] + X_d * [reach, 1.0] + offset)).max() < 0.003


def test_an_anchored_walk_starts_at_its_grasp_and_then_runs_where_the_demonstration_ran(tmp_path, vtbt_harness):
    """The search line 1 cm higher than the demonstration's and the edge 2 cm further along: anchored
    in z only, the path makes the height up over its first 4 cm, then runs at the demonstration's
    heights (the hanger does not move with the grasp), still relative to this grasp along x."""
    demo_grasp = np.array([GRASP[0] - 0.02, 0.0, GRASP[2] - 0.01])
    (tmp_path / "path.yaml").write_text(PATH + f"x_grasp: {demo_grasp.tolist()}\n")
    res = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"), anchor=[0.0, 1.0],
                                                   anchor_m=0.04)),
                                robot=strip_setup(tmp_path / "s", 2e5), max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    from skills.force_tracking_enclose.demo import load_demo

    X_d, _ = load_demo(str(tmp_path / "path.yaml"))
    traj = np.array(res.outputs["trajectory"])
    assert np.abs(traj[0] - np.array(GRASP)[[0, 2]]).max() < 0.003  # from this grasp
    late = np.linalg.norm(X_d, axis=1) > 0.045  # past the first 4 cm
    want = np.array(GRASP)[[0, 2]] + X_d[late] + [0.0, -0.01]
    assert late.sum() >= 4 and np.abs(traj[late] - want).max() < 0.003
    (tmp_path / "bare.yaml").write_text(PATH)
    from vtbt.errors import VtbtError

    tree = {"tree": "t", "blackboard": {"grasp": GRASP},
            "root": {**enclose("fixed", str(tmp_path / "bare.yaml"), anchor=[0.0, 1.0]), "name": "anchored"}}
    with pytest.raises(VtbtError, match=r"node 'anchored'.*anchor needs the demonstration's grasp"):
        vtbt_harness.run_tree(tree, robot=strip_setup(tmp_path / "s2", 2e5), max_time_s=5)


@pytest.mark.parametrize("params, said, stopped_by", [({"force_limit_px": 1.5}, "the limit 1.5", "force_limit"),
                                                     ({"timeout_s": 1.0}, "timed out", "timeout")])
def test_force_limit_or_timeout_stops_the_arm_and_fails(params, said, stopped_by, tmp_path, vtbt_harness):
    (tmp_path / "path.yaml").write_text(PATH)
    res = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"), **params)),
                                robot=strip_setup(tmp_path / "s", 2e5), max_time_s=60)
    assert res.status == "FAILURE" and said in res.reason, res.reason
    assert res.outputs["stopped_by"] == stopped_by


def test_the_limit_is_watched_between_waypoints(tmp_path, vtbt_harness):
    """One 8.6 cm step: read only at its end the shear passes a 4 px limit by far; watched at the
    pad's rate through the move, the arm stops on the way, at the limit."""
    (tmp_path / "path.yaml").write_text("step_m: 0.09\nwaypoints_m: [[0, 0], [-0.05, -0.07]]\n")
    peaks = {}
    for watch in (False, True):
        res = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"), force_limit_px=4.0,
                                                       watch_limit=watch)),
                                    robot=strip_setup(tmp_path / f"s{watch}", 2e5), max_time_s=60)
        assert res.status == "FAILURE" and "the limit 4" in res.reason, res.reason
        assert res.outputs["stopped_by"] == "force_limit"
        peaks[watch] = res.outputs["peak"]
        traj = np.array(res.outputs["trajectory"])
        if watch:  # stopped on the way: its last point short of the waypoint
            assert "between waypoints" in res.reason
            assert 0.01 < np.linalg.norm(traj[-1] - np.array(GRASP)[[0, 2]]) < 0.08
    assert peaks[False] > 6.0, peaks
    assert peaks[True] <= 4.3, peaks


def test_the_pads_own_force_estimate_is_limited_too(tmp_path, vtbt_harness):
    """The same 8.6 cm step with the marker limit out of reach: unlimited it pulls the strip to ~11 N;
    with shear_limit_n 3 the arm stops on the way, where the pad's own force estimate reaches 3 N."""
    (tmp_path / "path.yaml").write_text("step_m: 0.09\nwaypoints_m: [[0, 0], [-0.05, -0.07]]\n")
    runs = {}
    for limit_n in (0.0, 3.0):
        runs[limit_n] = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"),
                                                                 force_limit_px=100.0, shear_limit_n=limit_n)),
                                              robot=strip_setup(tmp_path / f"s{limit_n}", 2e5), max_time_s=60)
    free, limited = runs[0.0], runs[3.0]
    assert free.status == "SUCCESS" and free.outputs["peak_n"] > 6.0, (free.reason, free.outputs["peak_n"])
    assert limited.status == "FAILURE" and "the pad's shear force estimate" in limited.reason, limited.reason
    assert "the limit 3 N" in limited.reason and "between waypoints" in limited.reason
    assert limited.outputs["stopped_by"] == "force_limit"
    assert limited.outputs["peak_n"] <= 3.3 and limited.outputs["peak"] < 100.0
    traj = np.array(limited.outputs["trajectory"])
    assert 0.005 < np.linalg.norm(traj[-1] - np.array(GRASP)[[0, 2]]) < 0.06  # short of the waypoint (8.6 cm)


def test_a_walk_the_strip_holds_back_says_so(tmp_path, vtbt_harness):
    """A stiff strip holds the arm more than 1 mm short of a waypoint: the walk stops there and says
    why (held_back), so that a tree can let go gently instead of as after the force limit."""
    (tmp_path / "path.yaml").write_text(PATH)
    res = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"), waypoint_tolerance_m=0.001,
                                                   waypoint_timeout_s=1.0)),
                                robot=strip_setup(tmp_path / "s", 2e6), max_time_s=60)
    assert res.status == "FAILURE" and "did not settle" in res.reason, res.reason
    assert res.outputs["stopped_by"] == "held_back"
    assert res.outputs["peak"] < 25.0  # under the force limit: not what stopped it


@pytest.fixture(scope="module")
def learned(tmp_path_factory):
    """On the 'trained' strip: dataset D on a 1 cm grid, N_o, and the demonstration's force."""
    from vtbt.testing import Harness

    d = tmp_path_factory.mktemp("trained")
    (d / "path.yaml").write_text(PATH)
    h = Harness()
    scan = {"skill": "tactile_field_scan", "params": {"step_m": 0.01, "left_m": 0.06, "below_m": 0.08,
                                                      "top_z_m": GRASP[2], "settle_s": 0.05},
            "inputs": {"x_grasp": "{grasp}"}, "outputs": {"X": "{X}", "F": "{F}"}}
    py_trees.blackboard.Blackboard.clear()
    res = h.run_tree(grasp_then(scan), robot=strip_setup(d / "s", 2e5), max_time_s=120)
    assert res.status == "SUCCESS", res.reason
    X, F = np.array(res.outputs["X"]), np.array(res.outputs["F"])
    field, report = train_field(X, F, epochs=600, seed=0)
    save_field(field, str(d / "field.pt"), {"test": True})
    py_trees.blackboard.Blackboard.clear()
    res = h.run_tree(grasp_then(enclose("fixed", str(d / "path.yaml"))), robot=strip_setup(d / "s", 2e5), max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    from skills.force_tracking_enclose.demo import load_demo

    X_d, _ = load_demo(str(d / "path.yaml"))
    np.savez(d / "demo.npz", X_d=X_d, F_d=np.array(res.outputs["forces"]))
    py_trees.blackboard.Blackboard.clear()
    return d, len(X), report


def test_tracking_follows_the_demonstration_force_on_a_stiffer_strip(learned, tmp_path, vtbt_harness):
    d, n_points, report = learned
    assert n_points >= 40 and report.train_rmse_n < 0.5  # the grid was swept and N_o fits it
    demo = np.load(d / "demo.npz")["F_d"]
    stiff = strip_setup(tmp_path / "stiff", 3.5e5)
    errs = {}
    for method in ("fixed", "tracking"):
        py_trees.blackboard.Blackboard.clear()
        res = vtbt_harness.run_tree(grasp_then(enclose(method, str(d / "demo.npz"), field=str(d / "field.pt"))),
                                    robot=stiff, max_time_s=60)
        assert res.status == "SUCCESS", (method, res.reason)
        F = np.array(res.outputs["forces"])
        errs[method] = float(np.linalg.norm(F - demo, axis=1)[6:].mean())  # after Eq. 3's first 6 points
    print("force-tracking error vs the demonstration (px):", errs, "D points:", n_points)
    assert errs["tracking"] < 0.7 * errs["fixed"], errs  # measured here: 0.62 vs 1.17 px


def test_tracking_walks_a_steeply_rising_step_in_pieces(learned, tmp_path, vtbt_harness):
    """``rise_px``: where the last reading rose fast, the next step is walked in pieces, each read
    and given to Eq. 3 before the next: on the stiffer strip the shear rises in smaller increments
    and peaks lower than with whole steps."""
    d, _, _ = learned
    demo = np.load(d / "demo.npz")["F_d"]
    stiff = strip_setup(tmp_path / "stiff", 3.5e5)
    walks = {}
    for rise in (0.0, 0.5):
        py_trees.blackboard.Blackboard.clear()
        res = vtbt_harness.run_tree(grasp_then(enclose("tracking", str(d / "demo.npz"), field=str(d / "field.pt"),
                                                       rise_px=rise, min_piece_m=0.003)), robot=stiff, max_time_s=90)
        assert res.status == "SUCCESS", (rise, res.reason)
        walks[rise] = np.array(res.outputs["trajectory"]), np.linalg.norm(np.array(res.outputs["forces"]), axis=1)
    (T0, F0), (T, F) = walks[0.0], walks[0.5]
    print("shear per reading (px): whole steps", F0.round(2), "pieces", F.round(2))
    assert len(T0) == len(demo) and len(T) > len(demo) + 2  # pieces were walked
    assert np.diff(F).max() < np.diff(F0).max()  # the shear rose in smaller increments
    assert F.max() < F0.max()  # and Eq. 3, told on the way, kept it lower
    print("largest rise per reading (px): whole steps", np.diff(F0).max(), "pieces", np.diff(F).max(),
          "readings", len(T0), len(T))


def test_gradient_baseline_corrects_by_local_exploration(learned, tmp_path, vtbt_harness):
    """The paper's Sec. IV-C baseline: four exploratory moves per waypoint, then a local correction.
    It needs no dataset; it tracks the demonstration force better than the nominal path does."""
    d, _, _ = learned
    demo = np.load(d / "demo.npz")["F_d"]
    stiff = strip_setup(tmp_path / "stiff", 3.5e5)
    res = vtbt_harness.run_tree(grasp_then(enclose("gradient", str(d / "demo.npz"))), robot=stiff, max_time_s=120)
    assert res.status == "SUCCESS", res.reason
    F = np.array(res.outputs["forces"])
    py_trees.blackboard.Blackboard.clear()
    fixed = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(d / "demo.npz"))), robot=stiff, max_time_s=60)
    F0 = np.array(fixed.outputs["forces"])
    err, err0 = (float(np.linalg.norm(x - demo, axis=1)[6:].mean()) for x in (F, F0))
    print("gradient vs fixed force-tracking error (px):", err, err0)
    assert err < err0, (err, err0)


def test_rebase_compares_the_shear_relative_to_the_grasp(learned, tmp_path, vtbt_harness):
    """A demonstration whose grasp read 3 px more than this one (a pinch pressing the gel
    unevenly offsets every reading): on the same strip, the tracker chases the offset by moving the
    path; with ``rebase`` it compares the shear relative to the grasp and stays much nearer the nominal
    path (the field's own error still moves it a little)."""
    d, _, _ = learned
    with np.load(d / "demo.npz") as z:
        X_d, F_d = z["X_d"], z["F_d"]
    np.savez(tmp_path / "offset.npz", X_d=X_d, F_d=F_d + [3.0, 0.0])
    strip = strip_setup(tmp_path / "s", 2e5)
    off_path = {}
    for rebase in (False, True):
        py_trees.blackboard.Blackboard.clear()
        res = vtbt_harness.run_tree(grasp_then(enclose("tracking", str(tmp_path / "offset.npz"), field=str(d / "field.pt"),
                                                       rebase=rebase)), robot=strip, max_time_s=60)
        assert res.status == "SUCCESS", (rebase, res.reason)
        T = np.array(res.outputs["trajectory"]) - np.array(GRASP)[[0, 2]]
        off_path[rebase] = float(np.linalg.norm(T - X_d[:len(T)], axis=1).max())
        F = np.array(res.outputs["forces"])
        assert abs(F[0][0] - F_d[0][0]) < 1.0  # the recorded forces stay the pad's own, not rebased
    print("largest distance from the demonstration's path (m):", off_path)
    assert off_path[False] > 2 * off_path[True], off_path  # measured: 3.4 cm vs 1.2 cm


def test_a_walk_halted_beside_it_keeps_what_it_walked_and_retraces_it(tmp_path, vtbt_harness):
    """The hanging tree's guard fails the walk's parallel early: the halted walk still writes the
    waypoints it reached, and retrace_path takes the tool back along them to the grasp."""
    (tmp_path / "path.yaml").write_text(PATH)
    halted = {"sequence": [
        {"fallback": [
            {"parallel": [enclose("fixed", str(tmp_path / "path.yaml")),
                          {"force_failure": {"skill": "wait", "params": {"duration_s": 3.0}}}], "success": "one"},
            {"skill": "retrace_path", "params": {"plane_y": GRASP[1], "rpy_deg": UP}, "inputs": {"trajectory": "{trajectory}"},
             "outputs": {"reached": "{back}"}},
        ]},
    ]}
    res = vtbt_harness.run_tree(grasp_then(halted), robot=strip_setup(tmp_path / "s", 2e5), max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    traj = np.array(res.outputs["trajectory"])
    assert 2 <= len(traj) < 8  # halted part way along the 9 cm path
    assert res.outputs["stopped_by"] == "halted"
    assert np.linalg.norm(np.array(res.outputs["back"]) - GRASP) < 0.005  # back at the grasp


def test_tracking_started_shifted_walks_the_shifted_path(learned, vtbt_harness):
    """The hanging tree's walk again: the demonstration shifted (offset_m is where Eq. 4 starts);
    on the trained strip nothing pulls 5 px over the demonstration (above_px), so the shift stays."""
    d, _, _ = learned
    X_d = np.load(d / "demo.npz")["X_d"]
    shift = np.array([-0.01, -0.01])
    res = vtbt_harness.run_tree(grasp_then(enclose("tracking", str(d / "demo.npz"), field=str(d / "field.pt"),
                                                   offset_m=shift.tolist(), above_px=5.0)),
                                robot=strip_setup(d / "s", 2e5), max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    T = np.array(res.outputs["trajectory"]) - np.array(GRASP)[[0, 2]]
    assert len(T) == len(X_d) and np.abs(T - (X_d + shift)).max() < 0.004


def test_a_tracking_offset_beyond_the_shift_limit_is_refused_before_the_arm_moves(tmp_path, vtbt_harness):
    (tmp_path / "path.yaml").write_text(PATH)
    from vtbt.errors import VtbtError

    tree = {"tree": "t", "root": {**enclose("tracking", str(tmp_path / "path.yaml"), field="unused.pt",
                                            offset_m=[-0.05, 0.0], max_shift_m=0.03), "name": "reach"}}
    tree["blackboard"] = {"grasp": GRASP}
    with pytest.raises(VtbtError, match=r"node 'reach'.*offset_m \[-0.05, 0.0\] is beyond max_shift_m 0.03"):
        vtbt_harness.run_tree(tree, robot=strip_setup(tmp_path / "s", 2e5), max_time_s=5)


def test_the_sensors_shear_keeps_rising_where_the_markers_saturate(tmp_path, vtbt_harness):
    """The paper's proxy, the mean marker displacement, caps once the markers under the strip reach their
    limit (30 px each, the strip covering part of the gel); the pad's own shear estimate goes on rising."""
    (tmp_path / "path.yaml").write_text(PATH)
    robot = strip_setup(tmp_path / "s", 2e5)
    read = {}
    for source in ("markers", "sensor"):
        py_trees.blackboard.Blackboard.clear()
        res = vtbt_harness.run_tree(grasp_then(enclose("fixed", str(tmp_path / "path.yaml"), shear_from=source,
                                                       force_limit_px=40.0)), robot=robot, max_time_s=60)
        assert res.status == "SUCCESS", (source, res.reason)
        read[source] = np.linalg.norm(np.array(res.outputs["forces"]), axis=1)
        read[source + " N"] = np.array(res.outputs["forces_n"])  # the pad's own estimate beside either
    markers, sensor = read["markers"], read["sensor"]
    np.testing.assert_allclose(read["markers N"], read["sensor N"], rtol=1e-6)  # one walk, read two ways
    np.testing.assert_allclose(read["markers N"], sensor, rtol=1e-6)
    assert len(markers) == len(sensor)
    assert np.abs(markers[:4] - sensor[:4]).max() < 0.3  # a light pull: the same reading (1 px per N)
    assert sensor[-1] > 1.4 * markers[-1], (markers, sensor)  # measured here: 9.4 N against 5.9 px


def test_a_demonstration_or_field_read_otherwise_is_refused_before_the_arm_moves(tmp_path, vtbt_harness):
    import json

    from skills.force_tracking_enclose.model import TactileField
    from vtbt.errors import VtbtError

    X = np.array([[0.0, 0.0], [-0.01, -0.01]])
    np.savez(tmp_path / "old.npz", X_d=X, F_d=X)  # made before shear_from: markers
    np.savez(tmp_path / "new.npz", X_d=X, F_d=X, meta=np.array(json.dumps({"walk": {"shear_from": "sensor"}})))
    save_field(TactileField(), str(tmp_path / "field.pt"), {"shear_from": "markers"})

    def walk(demo: str) -> dict:
        node = {**enclose("tracking", str(tmp_path / demo), field=str(tmp_path / "field.pt"), shear_from="sensor"),
                "name": "walk"}
        return {"tree": "t", "blackboard": {"grasp": GRASP}, "root": node}

    robot = strip_setup(tmp_path / "s", 2e5)
    with pytest.raises(VtbtError, match=r"node 'walk'.*old.npz was read with shear from markers, the walk reads "
                                        r"shear_from sensor"):
        vtbt_harness.run_tree(walk("old.npz"), robot=robot, max_time_s=5)
    with pytest.raises(VtbtError, match=r"node 'walk'.*field.pt was trained on shear read from markers"):
        vtbt_harness.run_tree(walk("new.npz"), robot=robot, max_time_s=5)


def test_a_walk_keeps_its_clearance_from_the_free_arm(learned, tmp_path, vtbt_harness):
    """A free arm whose tip sits 1 cm beside the path's middle (world; there is none in this
    scene: the test is of where the arm is sent): each method walks round it at clearance_m and
    walks the rest of its path as it would have without it."""
    from skills.force_tracking_enclose.clearance import clear_of_segment

    d, _, _ = learned
    g = np.array(GRASP)[[0, 2]]
    tip = g + [-0.025 + 0.008, -0.035 - 0.006]  # 1 cm off the path's middle, on its right
    centre = tip + [0.17, 0.05]
    bb = {"centre": [float(centre[0]), 0.0, float(centre[1])], "tip": [float(tip[0]), 0.0, float(tip[1])]}
    for method in ("fixed", "tracking"):
        walked = {}
        for clearance in (0.0, 0.03):
            py_trees.blackboard.Blackboard.clear()
            node = enclose(method, str(d / "demo.npz"), field=str(d / "field.pt"), clearance_m=clearance)
            node["inputs"].update({"hanger_centre": "{centre}", "free_tip": "{tip}"})
            tree = grasp_then(node)
            tree["blackboard"].update(bb)
            res = vtbt_harness.run_tree(tree, robot=strip_setup(tmp_path / "s", 2e5), max_time_s=60)
            assert res.status == "SUCCESS", (method, clearance, res.reason)
            walked[clearance] = np.array(res.outputs["trajectory"])
        near = np.array([np.linalg.norm(clear_of_segment(p, centre, tip, 0.03) - p) > 0 for p in walked[0.0]])
        dist = np.linalg.norm(np.array([clear_of_segment(p, centre, tip, 0.03) for p in walked[0.03]])
                              - walked[0.03], axis=1)
        print(method, "waypoints inside 3 cm without clearance:", int(near.sum()), "with it, furthest inside (m):",
              dist.max())
        assert near.sum() >= 3  # the path would have passed within 3 cm
        assert dist.max() < 0.003  # walked round it (to the motion's 3 mm)
        if method == "fixed":
            assert np.abs(walked[0.03][~near] - walked[0.0][~near]).max() < 0.003  # the rest as it was
            tool_only, plain = walked[0.03], walked[0.0]

    # the palm behind the tool point too (palm_m; the tool points up here, so it lies below)
    from skills.force_tracking_enclose.clearance import segments_distance

    back = np.array([0.0, -0.05])
    py_trees.blackboard.Blackboard.clear()
    node = enclose("fixed", str(d / "demo.npz"), clearance_m=0.03, palm_m=[0.0, 0.05], palm_clearance_m=0.03)
    node["inputs"].update({"hanger_centre": "{centre}", "free_tip": "{tip}"})
    tree = grasp_then(node)
    tree["blackboard"].update(bb)
    res = vtbt_harness.run_tree(tree, robot=strip_setup(tmp_path / "s", 2e5), max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    gripper = [segments_distance(p, p + back, centre, tip) for p in np.array(res.outputs["trajectory"])]
    print("gripper's nearest to the arm: tool point kept clear", min(segments_distance(p, p + back, centre, tip)
                                                                      for p in tool_only), "all of it", min(gripper))
    assert min(segments_distance(p, p + back, centre, tip) for p in tool_only) < 0.02  # it reached into the arm
    assert min(gripper) > 0.03 - 0.003

    # the fingers ahead of the tool point kept off a hook's stem: here a wire 1.5 cm over the path's end
    end = g + np.array([-0.05, -0.07])
    stem = (end + [-0.01, 0.015], end + [0.005, 0.015])
    py_trees.blackboard.Blackboard.clear()
    node = enclose("fixed", str(d / "demo.npz"), fingers_m=[0.0, 0.01], hook_clearance_m=0.01)
    node["inputs"].update({"hanger_centre": "{stem_a}", "hook_top": "{stem_b}"})
    tree = grasp_then(node)
    tree["blackboard"].update({k: [float(p[0]), 0.0, float(p[1])] for k, p in zip(("stem_a", "stem_b"), stem)})
    res = vtbt_harness.run_tree(tree, robot=strip_setup(tmp_path / "s", 2e5), max_time_s=60)
    assert res.status == "SUCCESS", res.reason
    kept = np.array(res.outputs["trajectory"])
    ahead = np.array([0.0, 0.01])
    before = np.array([segments_distance(p, p + ahead, *stem) for p in plain])
    after = np.array([segments_distance(p, p + ahead, *stem) for p in kept])
    print("fingers' nearest to the stem: walked as it was", before.min(), "kept off it", after.min())
    moved = before < 0.01
    assert before.min() < 0.006 and moved.sum() >= 2  # the fingers would have reached the wire
    assert after.min() >= 0.01 - 1e-9
    assert np.abs(kept[~moved] - plain[~moved]).max() < 1e-9  # the rest as it was
    assert (kept[moved][:, 1] < plain[moved][:, 1]).all() and np.allclose(kept[moved][:, 0], plain[moved][:, 0])

    from vtbt.errors import VtbtError

    with pytest.raises(VtbtError, match=r"hook_clearance_m 0.01 needs inputs hanger_centre and hook_top"):
        vtbt_harness.run_tree({"tree": "t", "blackboard": {"grasp": GRASP}, "root": {
            **enclose("fixed", str(d / "demo.npz"), hook_clearance_m=0.01), "name": "hook"}},
            robot=strip_setup(tmp_path / "s3", 2e5), max_time_s=5)

    tree = {"tree": "t", "blackboard": {"grasp": GRASP},
            "root": {**enclose("fixed", str(d / "demo.npz"), clearance_m=0.03), "name": "clear"}}
    with pytest.raises(VtbtError, match=r"node 'clear'.*clearance_m 0.03 needs inputs hanger_centre and free_tip"):
        vtbt_harness.run_tree(tree, robot=strip_setup(tmp_path / "s2", 2e5), max_time_s=5)
