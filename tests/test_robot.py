"""Robot layer against MuJoCo physics: kinematics agree, motions respect limits, guards stop.

Every shipped setup and robot under robots/ is swept (add a folder, it is tested).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from vtbt.backends.mujoco.backend import MujocoBackend
from vtbt.backends.mujoco.scene import mjcf_prefix
from vtbt.errors import VtbtError
from vtbt.robot.config import ConfigError, load_setup
from vtbt.robot.kinematics import pose_error
from vtbt.robot.trajectory import JointTrajectory, Limits

ROOT = Path(__file__).parent.parent
SETUPS = sorted(p.parent.name for p in (ROOT / "robots").glob("*/setup.yaml"))
ROBOTS = sorted(p.parent.name for p in (ROOT / "robots").glob("*/robot.yaml"))
WALL = str(Path(__file__).parent / "robots" / "wall")


def _arms(backend):
    return [p for p in backend.robot.parts.values() if hasattr(p, "kinematics")]


@pytest.mark.parametrize("name", SETUPS + ROBOTS)
def test_pinocchio_fk_equals_mujoco(name):
    b = MujocoBackend(robot=name)
    b.start(0)
    m, d = b.model, b.data
    rng = np.random.default_rng(1)
    assert _arms(b), f"{name} has no arm"
    worst = 0.0
    for arm in _arms(b):
        mount = next(mt for mt in b.setup.mounts if arm.name.startswith(mt.prefix) and arm.name[len(mt.prefix):] in mt.robot.parts)
        kin = arm.kinematics
        pre = mjcf_prefix(mount)
        # every Pinocchio site/body frame that MuJoCo also has: sites of MJCF robots, links of URDFs
        pairs = []
        for f in kin.model.frames:
            sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, pre + f.name)
            bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, pre + f.name)
            if f.type == pin.FrameType.OP_FRAME and sid >= 0:
                pairs.append((f.name, "site", sid))
            elif f.type == pin.FrameType.BODY and bid >= 0:
                pairs.append((f.name, "body", bid))
        assert any(name == arm.cfg.tool for name, _, _ in pairs), "the tool frame is not compared"
        assert len(pairs) >= 8
        for _ in range(20):
            q = rng.uniform(np.maximum(kin.lower, -np.pi), np.minimum(kin.upper, np.pi))
            d.qpos[:] = m.qpos0
            d.qpos[arm.qadr] = q
            mujoco.mj_kinematics(m, d)
            for fname, kind, i in pairs:
                X = kin.fk(q, fname)
                p, R = (d.site_xpos[i], d.site_xmat[i]) if kind == "site" else (d.xpos[i], d.xmat[i])
                worst = max(worst, np.abs(X[:3, 3] - p).max(), np.abs(X[:3, :3] - R.reshape(3, 3)).max())
    assert worst < 1e-9, worst


@pytest.fixture(scope="module")
def gen3():
    b = MujocoBackend(robot="kinova_gen3_2f85")
    b.start(0)
    return b


def test_ik_reaches_50_random_reachable_poses(gen3):
    arm = gen3.robot.parts["arm"]
    kin = arm.kinematics
    rng = np.random.default_rng(7)
    lo, hi = np.maximum(kin.lower, -np.pi), np.minimum(kin.upper, np.pi)
    fails = []
    for i in range(50):
        X = kin.fk(rng.uniform(lo, hi))
        r = kin.ik(X, arm.home, seed=i)
        e = pose_error(X, kin.fk(r.q))
        ok = r.success and np.linalg.norm(e[:3]) <= 1e-3 and np.degrees(np.linalg.norm(e[3:])) <= 1.0
        ok = ok and kin.within_limits(r.q)
        if not ok:
            fails.append((i, r.position_error_m, r.rotation_error_rad))
    assert not fails, fails


def test_trajectories_respect_position_velocity_acceleration_and_jerk_limits(gen3):
    arm = gen3.robot.parts["arm"]
    kin, cfg = arm.kinematics, arm.cfg
    lim = Limits(kin.lower, kin.upper, cfg.velocity, cfg.acceleration, cfg.jerk)
    rng = np.random.default_rng(3)
    lo, hi = np.maximum(kin.lower, -np.pi), np.minimum(kin.upper, np.pi)
    dt = 1e-3
    for _ in range(10):
        traj = JointTrajectory(rng.uniform(lo, hi), rng.uniform(lo, hi), lim)
        t = np.arange(0, traj.duration + dt, dt)
        p, v, a = (np.array(x) for x in zip(*(traj.sample(ti) for ti in t)))
        jerk = np.diff(a, axis=0) / dt
        assert np.all(p >= lim.lower - 1e-9) and np.all(p <= lim.upper + 1e-9)
        assert np.all(np.abs(v) <= lim.velocity * (1 + 1e-6) + 1e-9)
        assert np.all(np.abs(a) <= lim.acceleration * (1 + 1e-6) + 1e-9)
        assert np.all(np.abs(jerk) <= lim.jerk * (1 + 1e-3) + 1e-6)
        assert np.allclose(p[-1], traj.q1, atol=1e-9) and np.allclose(v[-1], 0, atol=1e-9)
    with pytest.raises(VtbtError, match="outside"):
        JointTrajectory(arm.home, np.where(np.isfinite(kin.upper), kin.upper + 0.1, 0), lim)


def test_executed_joint_motion_tracks_within_the_velocity_limits():
    b = MujocoBackend(robot="kinova_gen3_2f85")
    b.start(0)
    arm = b.robot.parts["arm"]
    goal = arm.home + np.array([0.6, -0.4, 0.5, 0.5, -0.6, 0.4, 0.8])
    st = arm.move_joints(goal)
    peak = np.zeros(7)
    for _ in range(5000):
        b.step()
        peak = np.maximum(peak, np.abs(b.data.qvel[arm.vadr]))
        if st.done:
            break
    assert st.state == "succeeded", st.reason
    assert np.all(peak <= arm.cfg.velocity * 1.05), peak / arm.cfg.velocity
    assert np.abs(arm.q() - goal).max() < 2e-3


def _wall_force(b):
    m, d = b.model, b.data
    wall = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "wall")
    f, total = np.zeros(6), 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        if wall in (c.geom1, c.geom2):
            mujoco.mj_contactForce(m, d, i, f)
            total += f[0]
    return total


TIP = 0.0107  # fingertips stand this far ahead of the TCP along the tool axis
WALL_X = 0.68  # the wall's face


def _near_wall(b, gap):
    """Approach the wall: quickly to 2 cm, then at 1 cm/s to ``gap`` (impacts are impulses)."""
    arm = b.robot.parts["arm"]
    X = arm.fk()
    for g, speed in ((0.02, 0.15), (gap, 0.01)):
        X[0, 3] = WALL_X - TIP - g  # the tool points along +x at home
        st = b.run_until(arm.move_linear(X, speed_m_s=speed), 6000)
        assert st.state == "succeeded", st.reason
    return arm, X


def test_impedance_push_on_a_rigid_wall_settles_at_k_times_penetration():
    b = MujocoBackend(robot=WALL)
    b.start(0)
    b.model.geom_solref[mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_GEOM, "wall"), 0] = 0.002  # rigid
    arm, X = _near_wall(b, 0.0005)
    penetration = 0.03
    target = X.copy()
    x0 = target[0, 3]
    for k in range(int(0.035 / 0.01 / b.model.opt.timestep)):  # the target moves in at 1 cm/s
        target[0, 3] = min(x0 + 0.01 * k * b.model.opt.timestep, WALL_X - TIP + penetration)
        arm.stream(target)
        b.step()
    target[0, 3] = WALL_X - TIP + penetration
    st = arm.impedance(target)
    for _ in range(1000):
        b.step()
    K = arm.cfg.translational_stiffness
    f = _wall_force(b)
    assert st.state == "running"
    assert abs(f - K * penetration) <= 0.15 * K * penetration, (f, K * penetration)
    assert abs(np.linalg.norm(arm.wrench()[:3]) - f) < 0.05 * f  # the joint-torque estimate agrees


@pytest.mark.parametrize("limit_n,speed,solref", [(10.0, 0.02, 0.05), (5.0, 0.01, 0.05), (10.0, 0.01, 0.01)])
def test_wrench_limit_stops_the_arm_with_peak_at_most_1_5_f(limit_n, speed, solref):
    """Padded (solref 0.05) and firm (0.01) surfaces at contact-seeking speeds.

    A rigid impact's peak is set by the impulse (~ v * m_eff / contact time), not by the guard:
    at 5 cm/s on a firm wall it is 7x the limit whatever the control rate, so guarded approaches
    must be slow, as these are.
    """
    b = MujocoBackend(robot=WALL)
    b.start(0)
    b.model.geom_solref[mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_GEOM, "wall"), 0] = solref
    arm, X = _near_wall(b, 0.01)
    arm.ctrl.cfg.wrench_limit_n = limit_n
    goal = X.copy()
    goal[0, 3] += 0.06
    st = arm.move_linear(goal, speed_m_s=speed)
    peak = 0.0
    for _ in range(4000):
        b.step()
        peak = max(peak, _wall_force(b))
    assert st.state == "aborted" and st.reason.startswith("wrench limit"), st.reason
    assert arm.state().fault.startswith("wrench limit")
    assert limit_n * 0.9 <= peak <= 1.5 * limit_n, peak
    assert _wall_force(b) < limit_n  # it does not keep pressing


@pytest.mark.parametrize("depth,tolerance,reached", [(0.003, None, False), (0.003, 0.005, True), (0.01, 0.005, False)])
def test_a_linear_move_held_short_by_a_load_is_reached_only_within_its_tolerance(depth, tolerance, reached):
    """A goal inside a soft wall: the wall holds the tool short of it (as a held shirt drags the
    walk's arm). Strict, that aborts at the settle deadline; a tolerance accepts what lies within it."""
    b = MujocoBackend(robot=WALL)
    b.start(0)
    b.model.geom_solref[mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_GEOM, "wall"), 0] = 0.05
    arm, X = _near_wall(b, 0.01)
    arm.ctrl.cfg.wrench_limit_n = 1000.0
    goal = X.copy()
    goal[0, 3] += 0.01 + depth
    st = b.run_until(arm.move_linear(goal, speed_m_s=0.02, tolerance_m=tolerance), 8000)
    short = float(np.linalg.norm(goal[:3, 3] - arm.fk()[:3, 3]))
    assert 0.5 * depth < short < depth  # the wall did hold it short
    _reached_or_not(st, reached, "reached pose within tolerance")
    assert arm.state().fault == "" if reached else arm.state().fault.startswith("did not settle")


def _pushed_move(push, settle: tuple[float, float] | None = None, **move_kwargs):
    """A 3 cm move up while ``push(t)`` (N, or N and N m, world, on the gripper; t from the command)
    acts: the motion's status, its duration and the tool's distance from the goal at every step."""
    b = MujocoBackend(robot=WALL)
    b.start(0)
    arm = _arms(b)[0]
    if settle is not None:  # (N, N m): the settle's integral bound, else the robot's own
        arm.ctrl.cfg.settle_force_n, arm.ctrl.cfg.settle_torque_n_m = settle
    body = mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_BODY, "kinova_gen3_2f85/gripper_base")
    goal = arm.fk()
    goal[2, 3] += 0.03
    t0 = b.data.time
    st = arm.move_linear(goal, speed_m_s=0.05, **move_kwargs)
    off = []
    for _ in range(6000):
        w = push(b.data.time - t0, st.info["duration_s"])
        b.data.xfrc_applied[body, :len(w)] = w
        b.step()
        off.append((b.data.time - t0, float(np.linalg.norm(goal[:3, 3] - arm.fk()[:3, 3]))))
        if st.done:
            break
    return st, off


def _reached_or_not(st, reached: bool, how: str) -> None:
    if reached:
        assert st.state == "succeeded" and st.reason.startswith(how), st.reason
    else:
        assert st.state == "aborted" and st.reason.startswith("did not settle"), st.reason


@pytest.mark.parametrize("amplitude_n,tolerance,reached", [(3.0, None, False), (3.0, 0.005, True), (12.0, 0.005, False)])
def test_a_linear_move_rocked_by_a_load_is_reached_if_it_stays_within_its_tolerance(amplitude_n, tolerance, reached):
    """A 2 Hz push on the gripper keeps the tool moving about the goal (as a swinging shirt does):
    never still, it cannot settle strictly; kept within the tolerance for a second, it is reached."""
    st, _ = _pushed_move(lambda t, _: [amplitude_n * np.sin(2 * np.pi * 2.0 * t), 0.0, 0.0], tolerance_m=tolerance)
    _reached_or_not(st, reached, "reached pose within tolerance")


@pytest.mark.parametrize("tolerance_deg,reached", [(None, False), (4.0, True)])
def test_a_linear_move_turned_by_a_load_is_reached_only_within_its_rotational_tolerance(tolerance_deg, reached):
    """A steady torque on the gripper (a stiff shirt pulling on the pinch off the tool's axis) turns
    the tool 2-3 deg: outside the default 1 deg band that aborts, within a 4 deg tolerance it is reached."""
    extra = {} if tolerance_deg is None else {"tolerance_rad": np.radians(tolerance_deg)}
    st, off = _pushed_move(lambda t, _: [0.0, 0.0, 0.0, 3.5, 0.0, 0.0], tolerance_m=0.005, **extra)
    turned_deg = float(st.reason.split(" mm, ")[1].split(" deg")[0])
    assert off[-1][1] < 0.005  # the position settled: only the rotation decides
    assert 1.5 < turned_deg < 4.0, st.reason
    _reached_or_not(st, reached, "reached pose within tolerance")


@pytest.mark.parametrize("settle,reached", [((20.0, 2.0), False), ((40.0, 4.0), True)])
def test_a_linear_move_overcomes_a_steady_pull_up_to_its_settle_force(settle, reached):
    """A steady 26 N pull down on the gripper (a stiff shirt caught on the hanger): the settle's
    integral, bounded at the default 20 N and 2 N m, leaves the tool held ~1 cm short and the move
    aborts; bounded at 40 N and 4 N m it brings the tool to the goal."""
    st, off = _pushed_move(lambda t, _: [0.0, 0.0, -26.0], settle=settle)
    assert (off[-1][1] < 1e-3) == reached, (off[-1], st.reason)
    _reached_or_not(st, reached, "reached pose (")


@pytest.mark.parametrize("settle_timeout_s,reached", [(3.0, False), (5.0, True)])
def test_a_linear_move_held_back_then_let_go_settles_within_its_settle_timeout(settle_timeout_s, reached):
    """A pull holds the tool back until 2.5 s after the timed motion (as a shirt caught on the hanger
    tip does, then slips): the default 3 s is too short to settle after it; 5 s is enough."""
    st, off = _pushed_move(lambda t, duration: [0.0, 0.0, -26.0 if t < duration + 2.5 else 0.0],
                           settle_timeout_s=settle_timeout_s)
    let_go = st.info["duration_s"] + 2.5
    assert max(d for t, d in off if let_go - 0.5 < t < let_go) > 0.005  # held well off the goal until let go
    _reached_or_not(st, reached, "reached pose (")


def test_watchdog_stops_a_stream_that_goes_quiet(gen3):
    b = gen3
    b.start(0)
    arm = b.robot.parts["arm"]
    X = arm.fk()
    X[2, 3] -= 0.01
    st = arm.stream(X)
    for _ in range(50):  # 0.1 s: fed every step
        arm.stream(X)
        b.step()
    assert st.state == "running"
    for _ in range(200):  # 0.4 s without a new target
        b.step()
    assert st.state == "aborted" and "watchdog" in st.reason
    q = arm.q()
    for _ in range(250):
        b.step()
    assert np.abs(arm.q() - q).max() < 1e-3  # holding still


def test_pick_and_place_tree_moves_the_block(vtbt_harness):
    b = MujocoBackend(robot="gen3_table")
    res = vtbt_harness.run_tree(str(ROOT / "trees" / "pick_place_block.yaml"), backend=b, max_time_s=60)
    assert res.status == "SUCCESS", (res.failed_node, res.reason)
    block = b.data.xpos[mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_BODY, "block")]
    target = np.array([0.45, 0.2, 0.02])
    assert np.linalg.norm(block[:2] - target[:2]) < 0.01, block
    assert abs(block[2] - 0.02) < 0.003
    assert res.outputs["held"] is True
    assert res.outputs["overhead_rgb"].shape == (480, 640, 3)


def test_move_to_pose_reports_where_the_tool_ended(vtbt_harness):
    b = MujocoBackend(robot="kinova_gen3_2f85")
    goal = [0.45, 0.05, 0.35]
    res = vtbt_harness.run_skill("move_to_pose", backend=b, max_time_s=20,
                                 inputs={"position": [0.45, 0.05, 0.40], "offset": [0.0, 0.0, -0.05]})
    assert res.status == "SUCCESS", res.reason
    assert np.linalg.norm(np.asarray(res.outputs["reached_position"]) - goal) < 0.005
    assert np.allclose(res.outputs["reached"][:3, 3], res.outputs["reached_position"])


def test_unreachable_pose_is_a_clear_failure(vtbt_harness):
    b = MujocoBackend(robot="kinova_gen3_2f85")
    res = vtbt_harness.run_skill("move_to_pose", inputs={"position": [2.0, 0.0, 0.5]}, backend=b)
    assert res.status == "FAILURE" and "no IK solution" in res.reason


def test_skill_without_the_part_fails_at_setup(vtbt_harness):
    with pytest.raises(VtbtError, match="has no part 'left_arm'"):
        vtbt_harness.run_skill("move_joints", params={"arm": "left_arm"}, backend=MujocoBackend(robot="kinova_gen3_2f85"))


def test_bad_robot_config_names_file_and_line(tmp_path):
    (tmp_path / "robot.yaml").write_text("name: bad\nmjcf: nope.xml\nparts:\n  arm:\n    type: arm\n    joints: [a]\n"
                                         "    limits: {velocity: [1, 2]}\n    gains: {kp: 1, kd: 1, ki: 3}\n")
    with pytest.raises(ConfigError) as e:
        load_setup(str(tmp_path))
    text = str(e.value)
    assert f"{tmp_path}/robot.yaml:2:7" in text and "MJCF file not found" in text
    assert ":7:" in text and "'velocity' must be 1 numbers" in text
    assert "unknown field 'ki' in gains" in text


def test_runs_are_deterministic_and_states_restore():
    def run_once():
        b = MujocoBackend(robot="gen3_table")
        b.start(5)
        arm, grip = b.robot.parts["arm"], b.robot.parts["gripper"]
        b.run_until(arm.move_joints(arm.home + 0.3), 4000)
        b.run_until(grip.grasp(), 1000)
        return b, b.data.qpos.copy()

    b, qa = run_once()
    _, qb = run_once()
    assert np.array_equal(qa, qb)  # bit-identical under the same seed
    saved = b.get_state()
    arm = b.robot.parts["arm"]
    b.run_until(arm.move_joints(arm.home), 4000)
    b.set_state(saved)
    assert np.array_equal(b.data.qpos, qa)
    for _ in range(200):  # the controllers hold the restored posture, not the last goal
        b.step()
    assert np.abs(b.data.qpos[arm.qadr] - qa[arm.qadr]).max() < 2e-3


def test_skills_on_a_robot_through_the_harness(vtbt_harness):
    res = vtbt_harness.run_skill("move_joints", robot="kinova_gen3_2f85")
    assert res.status == "SUCCESS"  # home from home: nothing to do, done at once
    res = vtbt_harness.run_tree({"tree": "t", "root": {"sequence": [
        {"skill": "close_gripper", "params": {"timeout_s": 3.0}},
    ]}}, robot="kinova_gen3_2f85")
    assert res.status == "FAILURE" and "without meeting an object" in res.reason
    res = vtbt_harness.run_tree({"tree": "t", "root": {"parallel": [
        {"skill": "open_gripper", "outputs": {}},
        {"skill": "wait_for", "params": {"condition": "{opened} == 1", "timeout_s": 0.5}},
    ]}}, robot="kinova_gen3_2f85", blackboard={"opened": 0})
    assert res.status == "FAILURE" and "still false after 0.5 s (opened=0)" in res.reason


def test_look_at_writes_rgb_and_metric_depth(vtbt_harness):
    res = vtbt_harness.run_skill("look_at", params={"camera": "overhead"}, robot="gen3_table")
    assert res.status == "SUCCESS"
    frame = res.outputs["frame"]
    assert res.outputs["rgb"].shape == (480, 640, 3) and res.outputs["rgb"].std() > 5
    # most pixels see the table, 1.2 m below the camera along the optical axis
    assert abs(float(np.median(frame.depth_m)) - 1.2) < 0.005
    assert np.allclose(frame.X_WC[:3, 2], [0, 0, -1], atol=1e-6)  # optical axis looks down


def test_a_firmer_regrasp_squeezes_with_its_own_force():
    """Closing again with more force on what the fingers already hold reaches the new force (the
    hanging tree grips the shirt at 10 N to search, then at 20 N to carry it)."""
    from vtbt.robot.config import GripperConfig
    from vtbt.robot.control import GripperController

    c = GripperController(GripperConfig(joints=["a", "b"], actuators=["a", "b"], max_width_m=0.14))
    q, dq = np.array([0.0002, 0.0002]), np.zeros(2)  # cloth: the fingers stop 0.4 mm apart
    for force in (10.0, 20.0):
        st = c.command(0.0, 0.05, force, True)
        for _ in range(2000):
            f = c.step(0.0, 0.002, q, dq)
        assert st.done and np.allclose(-f, force), (force, f, st.reason)
