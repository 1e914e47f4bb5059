"""Controllers and guards that run in a backend's control loop (>= 250 Hz), not in the tree tick.

The tree sets goals (messages) and polls :class:`MotionStatus`; every control step the backend
feeds measured joint state, the model's bias torques (gravity + Coriolis: MuJoCo's or the robot
firmware's) and the external joint torques, and applies the returned torques. The guards live
here, checked every step: wrench limit, joint position and velocity limits, command watchdog.
A tripped guard holds the arm where it is and aborts the active motion with the reason.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .config import ArmConfig, GripperConfig
from .kinematics import Kinematics, pose_error
from .messages import LINEAR_SETTLE_RAD, ImpedanceHold, JointMove, LinearMove, MotionStatus, Stop, StreamTarget
from .trajectory import JointTrajectory, Limits, PathTiming


def _slerp_pose(X0: np.ndarray, X1: np.ndarray, s: float, dlog: np.ndarray) -> np.ndarray:
    X = np.eye(4)
    X[:3, 3] = X0[:3, 3] + s * (X1[:3, 3] - X0[:3, 3])
    X[:3, :3] = pin.exp3(s * dlog) @ X0[:3, :3]
    return X


class ArmController:
    """Joint-trajectory tracking (PD + bias), Cartesian impedance, and the arm's guards."""

    def __init__(self, cfg: ArmConfig, kin: Kinematics):
        self.cfg = cfg
        self.kin = kin
        self.limits = Limits(kin.lower, kin.upper, cfg.velocity, cfg.acceleration, cfg.jerk)
        self.mode = "hold"
        self.q_hold: np.ndarray | None = None
        self.status = MotionStatus(state="succeeded")
        self.fault = ""
        self.K = np.diag([cfg.translational_stiffness] * 3 + [cfg.rotational_stiffness] * 3)
        self._set_damping(cfg.translational_stiffness, cfg.rotational_stiffness)
        self.tau = np.zeros(kin.nq)
        self.integral = np.zeros(6)
        self.dt = 0.002
        self._t_prev: float | None = None
        self._eye6, self._eyen = np.eye(6), np.eye(kin.nq)
        self.F = np.zeros(6)
        self.X = np.eye(4)
        self.last_cmd_s = 0.0
        self.peak_force_n = 0.0

    def reset(self) -> None:
        """Forget the motion: hold wherever the next control step finds the arm."""
        self.mode, self.q_hold, self.fault = "hold", None, ""
        self.status = MotionStatus(state="succeeded")

    def _set_damping(self, kt: float, kr: float) -> None:
        z = self.cfg.damping_ratio
        # effective end-effector mass ~2 kg and rotational inertia ~0.03 kg m^2 for a 7-DoF arm
        self.D = np.diag([2 * z * np.sqrt(kt * 2.0)] * 3 + [2 * z * np.sqrt(kr * 0.03)] * 3)

    # -- commands (from the tree side) --------------------------------------------------------
    def command(self, cmd: object, t: float, q: np.ndarray) -> MotionStatus:
        """Start a new motion; the previous one is aborted as superseded."""
        if self.status.state == "running":
            self.status.state, self.status.reason = "aborted", "superseded by a new command"
        status = MotionStatus()
        self.fault = ""
        self.t0 = t
        self.last_cmd_s = t
        self.q_start = q.copy()
        self.peak_force_n = 0.0
        self.integral = np.zeros(6)
        if isinstance(cmd, JointMove):
            self.traj = JointTrajectory(q, np.asarray(cmd.q_goal, float), self.limits.scaled(cmd.speed_scale))
            self.mode = "joint"
            status.info["duration_s"] = self.traj.duration
        elif isinstance(cmd, LinearMove):
            X0 = self.kin.fk(q)
            X1 = np.asarray(cmd.X_WT_goal, float)
            self.path = (X0, X1, pin.log3(X1[:3, :3] @ X0[:3, :3].T))
            length = np.array([np.linalg.norm(X1[:3, 3] - X0[:3, 3]), np.linalg.norm(self.path[2])])
            v = np.array([cmd.speed_m_s, cmd.speed_rad_s])
            self.timing = PathTiming(length, v, 4 * v, 40 * v)
            self.mode = "linear"
            self.tolerance_m, self.tolerance_rad = cmd.tolerance_m, cmd.tolerance_rad
            self.settle_timeout_s = cmd.settle_timeout_s
            # anti-windup bound of the settle's integral wrench: the most of a load's pull it overcomes
            self.i_max = np.array([self.cfg.settle_force_n] * 3 + [self.cfg.settle_torque_n_m] * 3)
            self.in_band_since: float | None = None
            status.info["duration_s"] = self.timing.duration
        elif isinstance(cmd, ImpedanceHold):
            self.target = np.asarray(cmd.X_WT_target, float)
            if cmd.stiffness is not None:
                kt, kr = cmd.stiffness
                self.K = np.diag([kt] * 3 + [kr] * 3)
                self._set_damping(kt, kr)
            self.mode = "impedance"
        elif isinstance(cmd, StreamTarget):
            self.target = np.asarray(cmd.X_WT_target, float)
            self.mode = "stream"
        elif isinstance(cmd, Stop):
            self._halt(q, cmd.reason, status, aborted=False)
            return status
        else:
            raise TypeError(f"unknown arm command {cmd!r}")
        self.status = status
        return status

    def refresh(self, X_WT: np.ndarray, t: float) -> None:
        """A new streamed target (keeps the watchdog fed)."""
        self.target = np.asarray(X_WT, float)
        self.last_cmd_s = t

    def _halt(self, q: np.ndarray, reason: str, status: MotionStatus | None = None, aborted: bool = True) -> None:
        self.mode = "hold"
        self.q_hold = q.copy()
        st = status or self.status
        if st.state == "running" or status is not None:
            st.state = "aborted" if aborted else "succeeded"
            st.reason = reason
        self.status = st
        if aborted:
            self.fault = reason

    # -- the control step ---------------------------------------------------------------------
    def step(self, t: float, q: np.ndarray, dq: np.ndarray, bias: np.ndarray, tau_ext: np.ndarray) -> np.ndarray:
        cfg = self.cfg
        if self._t_prev is not None and t > self._t_prev:
            self.dt = t - self._t_prev
        self._t_prev = t
        X, J = self.kin.fk_jacobian(q)
        self.X = X
        # external wrench on the tool from the joint torques contact causes (what torque-sensing arms
        # do): least squares of J^T F = tau_ext, lightly damped near singularities
        JJt = J @ J.T + 1e-6 * self._eye6
        self.F = np.linalg.solve(JJt, J @ tau_ext)
        force = float(np.linalg.norm(self.F[:3]))
        if self.q_hold is None:
            self.q_hold = q.copy()
        if self.mode not in ("hold", "reflex"):
            self.peak_force_n = max(self.peak_force_n, force)
            self.status.info["peak_force_n"] = self.peak_force_n
            if force > cfg.wrench_limit_n:
                self._halt(q, f"wrench limit: |F| = {force:.1f} N > {cfg.wrench_limit_n:g} N")
                # reflex: no position stiffness for a moment, so the contact pushes the arm back
                # instead of the arm pressing on; then hold wherever it came to rest
                self.mode, self.reflex_until = "reflex", t + 0.15
            elif np.any(np.abs(dq) > cfg.velocity_guard * cfg.velocity):
                j = int(np.argmax(np.abs(dq) / cfg.velocity))
                self._halt(q, f"velocity guard: joint {cfg.joints[j]} at {dq[j]:.2f} rad/s")
            elif not self.kin.within_limits(q, -0.01):
                j = int(np.argmax(np.maximum(self.kin.lower - q, q - self.kin.upper)))
                self._halt(q, f"joint limit: {cfg.joints[j]} at {q[j]:.3f} rad")
            elif self.mode == "stream" and t - self.last_cmd_s > cfg.watchdog_s:
                self._halt(q, f"watchdog: no new target for {t - self.last_cmd_s:.3f} s (limit {cfg.watchdog_s:g} s)")

        if self.mode == "reflex":
            tau = -cfg.kd * dq
            if t >= self.reflex_until:
                self.mode, self.q_hold = "hold", q.copy()
        elif self.mode == "hold":
            tau = cfg.kp * (self.q_hold - q) - cfg.kd * dq
        elif self.mode == "joint":
            te = t - self.t0
            qr, dqr, _ = self.traj.sample(te)
            tau = cfg.kp * (qr - q) + cfg.kd * (dqr - dq)
            self.status.progress = min(1.0, te / max(self.traj.duration, 1e-9))
            if te >= self.traj.duration:
                err = float(np.max(np.abs(self.traj.q1 - q)))
                if err < 2e-3 and float(np.max(np.abs(dq))) < 0.02:
                    self._finish(q, f"reached goal (max joint error {err:.4f} rad)", self.traj.q1)
                elif te > self.traj.duration + 2.0:
                    self.status.info.update(unsettled=True, error_rad=err)
                    self._halt(q, f"did not settle at the goal: max joint error {err:.4f} rad")
        else:
            if self.mode == "linear":
                te = t - self.t0
                s, ds = self.timing.sample(te)
                X0, X1, dlog = self.path
                Xt = _slerp_pose(X0, X1, s, dlog)
                vt = np.concatenate([(X1[:3, 3] - X0[:3, 3]) * ds, dlog * ds])
                self.status.progress = min(1.0, te / max(self.timing.duration, 1e-9))
            else:
                Xt, vt = self.target, np.zeros(6)
            e = pose_error(Xt, X)
            v = J @ dq
            wrench = self.K @ e + self.D @ (vt - v)
            if self.mode == "linear" and te >= self.timing.duration:  # settle: integral removes payload sag
                self.integral = np.clip(self.integral + self.K @ e * (2.0 * self.dt), -self.i_max, self.i_max)
                wrench = wrench + self.integral
            # damped pseudo-inverse for the nullspace projector; posture = where the motion began
            N = self._eyen - J.T @ np.linalg.solve(JJt + 1e-4 * self._eye6, J)
            tau = J.T @ wrench + N @ (cfg.nullspace_kp * (self.q_start - q) - 0.1 * cfg.kd * dq) - 0.05 * cfg.kd * dq
            if self.mode == "linear" and te >= self.timing.duration:
                pe, re = float(np.linalg.norm(e[:3])), float(np.linalg.norm(e[3:]))
                if pe < 1e-3 and re < LINEAR_SETTLE_RAD and float(np.linalg.norm(v[:3])) < 0.005:
                    self._finish(q, f"reached pose (error {pe * 1e3:.2f} mm, {np.degrees(re):.2f} deg)")
                else:  # a load that drags or rocks the tool: kept inside a tolerance for a second will do
                    tol = self.tolerance_m
                    if tol is None or pe >= tol or re >= self.tolerance_rad:
                        self.in_band_since = None
                    elif self.in_band_since is None:
                        self.in_band_since = te
                    if te > self.timing.duration + self.settle_timeout_s:
                        if self.in_band_since is not None and te - self.in_band_since >= 1.0:
                            self._finish(q, f"reached pose within tolerance ({pe * 1e3:.2f} mm, {np.degrees(re):.2f} deg; "
                                            f"within {tol * 1e3:.1f} mm, {np.degrees(self.tolerance_rad):.1f} deg "
                                            f"for {te - self.in_band_since:.1f} s)")
                        else:
                            speed = float(np.linalg.norm(v[:3]))
                            band = ""
                            if tol is not None and self.in_band_since is None:
                                band = f"; outside {tol * 1e3:.1f} mm, {np.degrees(self.tolerance_rad):.1f} deg"
                            elif tol is not None:
                                band = f"; within its tolerance only the last {te - self.in_band_since:.1f} s"
                            self.status.info.update(unsettled=True, error_m=float(pe), error_rad=float(re))
                            self._halt(q, f"did not settle at the pose: error {pe * 1e3:.1f} mm, {np.degrees(re):.1f} deg, "
                                          f"moving at {speed * 1e3:.1f} mm/s{band}")
            elif self.mode == "impedance":
                self.status.info["error_m"] = float(np.linalg.norm(e[:3]))
                self.status.info["force_n"] = force
        tau = tau + bias
        self.tau = np.clip(tau, -cfg.effort, cfg.effort)
        return self.tau

    def _finish(self, q: np.ndarray, reason: str, hold: np.ndarray | None = None) -> None:
        self.mode = "hold"
        self.q_hold = (hold if hold is not None else q).copy()
        self.status.state, self.status.reason, self.status.progress = "succeeded", reason, 1.0


class GripperController:
    """Two fingers, each position-controlled toward half the target width with a force ceiling.

    Closing on an object, the reference runs ahead of the blocked fingers and the finger force
    saturates at the ceiling: that is the grip force. ``object_held`` = stalled, pressing, and
    wider than ``min_object_m``.
    """

    def __init__(self, cfg: GripperConfig):
        self.cfg = cfg
        self.target = self.aim = cfg.max_width_m
        self.speed = cfg.speed_m_s
        self.force = cfg.force_n
        self.ref: np.ndarray | None = None
        self.status = MotionStatus(state="succeeded")
        self.grasping = False
        self.stall_s = self.still_s = 0.0
        self.width = 0.0
        self.width_rate = 0.0
        self.applied = 0.0
        self.held = False

    def reset(self) -> None:
        self.ref = None
        self.status = MotionStatus(state="succeeded")

    def command(self, width_m: float, speed_m_s: float, force_n: float, grasp: bool) -> MotionStatus:
        cfg = self.cfg
        if self.status.state == "running":
            self.status.state, self.status.reason = "aborted", "superseded by a new command"
        self.target = float(np.clip(width_m, 0.0, cfg.max_width_m))
        self.force = float(np.clip(force_n, 0.0, cfg.max_force_n))
        # a grasp aims past closed, so the finger force reaches its ceiling on thin things (cloth) too
        # (this command's ceiling: aimed by the last one's, a firmer re-grasp stayed at the old force)
        self.aim = -2.0 * self.force / cfg.kp if grasp else self.target
        self.speed = float(np.clip(speed_m_s, 1e-3, cfg.max_speed_m_s))
        self.grasping = grasp
        self.stall_s = self.still_s = 0.0
        self.status = MotionStatus()
        return self.status

    def step(self, t: float, dt: float, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        cfg = self.cfg
        if self.ref is None:
            self.ref = q.copy()
        half = self.aim / 2
        step = self.speed / 2 * dt
        self.ref = self.ref + np.clip(half - self.ref, -step, step)
        f = np.clip(cfg.kp * (self.ref - q) - cfg.kd * dq, -self.force, self.force)
        self.width = float(q.sum())
        self.width_rate = float(dq.sum())
        self.applied = float(-f.mean())  # closing force per finger, > 0 when squeezing
        pressing = np.all(np.abs(f) >= 0.95 * self.force) and self.force > 0
        stalled = abs(self.width_rate) < 2e-3
        self.stall_s = self.stall_s + dt if (stalled and pressing) else 0.0
        self.still_s = self.still_s + dt if stalled else 0.0
        self.held = bool(self.stall_s > 0.05 and self.applied > 0 and self.width > cfg.min_object_m)
        st = self.status
        if st.state == "running":
            at_ref = np.all(np.abs(self.ref - half) < 1e-9)
            if self.held and self.grasping:
                st.state, st.reason = "succeeded", f"holding an object {self.width * 1e3:.1f} mm wide at {self.applied:.1f} N"
            elif self.grasping and self.width <= cfg.min_object_m and stalled and self.stall_s > 0.05:
                st.state, st.reason = "aborted", f"closed to {self.width * 1e3:.1f} mm without meeting an object"
                st.info["closed_empty"] = True
            elif at_ref and abs(self.width - self.target) < 1.5e-3 and stalled:
                if self.grasping:
                    st.state, st.reason = "aborted", f"closed to {self.width * 1e3:.1f} mm without meeting an object"
                    st.info["closed_empty"] = True
                else:
                    st.state, st.reason = "succeeded", f"at {self.width * 1e3:.1f} mm"
            elif at_ref and self.still_s > 0.3 and not self.grasping:
                st.state, st.reason = "succeeded", f"blocked at {self.width * 1e3:.1f} mm (target {self.target * 1e3:.1f} mm)"
            st.info["width_m"] = self.width
        return f
