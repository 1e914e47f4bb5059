"""Jerk-limited motion through ruckig, offline: plan once, sample at the control rate.

Never ruckig's intermediate waypoints (the open-source build sends them to a remote service);
multi-segment motions are chained plans. ruckig ignores position limits, so every plan's
per-joint extrema are checked against them here before it is accepted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory

from ..errors import VtbtError


@dataclass(frozen=True)
class Limits:
    """Per-joint kinematic limits (rad, rad/s, rad/s^2, rad/s^3 or m for prismatic)."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray

    def scaled(self, s: float) -> "Limits":
        """Slower limits: velocity x s, acceleration x s^2, jerk x s^3 (same shape in time)."""
        if not 0.0 < s <= 1.0:
            raise VtbtError(f"speed scale must be in (0, 1], got {s}")
        return Limits(self.lower, self.upper, self.velocity * s, self.acceleration * s**2, self.jerk * s**3)


class JointTrajectory:
    """A time-optimal, time-synchronised, jerk-limited rest-to-rest joint motion."""

    def __init__(self, q0: np.ndarray, q1: np.ndarray, limits: Limits):
        q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
        n = len(q0)
        if len(q1) != n:
            raise VtbtError(f"goal has {len(q1)} joints, the arm has {n}")
        for name, q in (("start", q0), ("goal", q1)):
            bad = np.flatnonzero((q < limits.lower - 1e-9) | (q > limits.upper + 1e-9))
            if bad.size:
                j = bad[0]
                raise VtbtError(f"{name} joint {j} = {q[j]:.4f} is outside [{limits.lower[j]:.4f}, {limits.upper[j]:.4f}]")
        inp = InputParameter(n)
        inp.current_position = q0.tolist()
        inp.current_velocity = [0.0] * n
        inp.current_acceleration = [0.0] * n
        inp.target_position = q1.tolist()
        inp.target_velocity = [0.0] * n
        inp.target_acceleration = [0.0] * n
        inp.max_velocity = limits.velocity.tolist()
        inp.max_acceleration = limits.acceleration.tolist()
        inp.max_jerk = limits.jerk.tolist()
        self._traj = Trajectory(n)
        result = Ruckig(n).calculate(inp, self._traj)
        if result not in (Result.Working, Result.Finished):
            raise VtbtError(f"ruckig could not plan the motion: {result}")
        self.duration = float(self._traj.duration)
        self.q0, self.q1, self.limits = q0, q1, limits
        for j, ext in enumerate(self._traj.position_extrema):
            if ext.min < limits.lower[j] - 1e-9 or ext.max > limits.upper[j] + 1e-9:
                raise VtbtError(f"planned motion of joint {j} reaches [{ext.min:.4f}, {ext.max:.4f}], outside its limits "
                                f"[{limits.lower[j]:.4f}, {limits.upper[j]:.4f}]")

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration at time ``t`` (clamped to [0, duration])."""
        p, v, a = self._traj.at_time(min(max(t, 0.0), self.duration))
        return np.asarray(p), np.asarray(v), np.asarray(a)


class PathTiming:
    """Jerk-limited timing s(t) in [0, 1] of a geometric path of the given lengths.

    The limits of s are the tightest of each coordinate's limit divided by its length, so a
    straight Cartesian line honours both its translational and rotational speed limits.
    """

    def __init__(self, lengths: np.ndarray, v_max: np.ndarray, a_max: np.ndarray, j_max: np.ndarray):
        lengths = np.abs(np.asarray(lengths, float))
        moving = lengths > 1e-9
        if not moving.any():  # a zero-length path
            self.duration = 0.0
            self._traj = None
            return
        L = lengths[moving]
        vs = float(np.min(np.asarray(v_max, float)[moving] / L))
        as_ = float(np.min(np.asarray(a_max, float)[moving] / L))
        js = float(np.min(np.asarray(j_max, float)[moving] / L))
        inp = InputParameter(1)
        inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
        inp.target_position, inp.target_velocity, inp.target_acceleration = [1.0], [0.0], [0.0]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [vs], [as_], [js]
        self._traj = Trajectory(1)
        result = Ruckig(1).calculate(inp, self._traj)
        if result not in (Result.Working, Result.Finished):
            raise VtbtError(f"ruckig could not time the path: {result}")
        self.duration = float(self._traj.duration)

    def sample(self, t: float) -> tuple[float, float]:
        """s and ds/dt at time ``t``."""
        if self._traj is None:
            return 1.0, 0.0
        p, v, _ = self._traj.at_time(min(max(t, 0.0), self.duration))
        return float(p[0]), float(v[0])
