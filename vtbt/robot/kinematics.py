"""Arm kinematics through Pinocchio, from the same robot MJCF that MuJoCo simulates.

The model keeps only the arm's joints (others, e.g. fingers, are locked at zero); the arm's base
is placed in the world by ``X_WB`` (its mount in a scene), so every pose here is in world.
IK is damped least squares with joint limits, restarted from seeded random configurations
when a start stalls (7-DoF arms have joint-limit minima).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import VtbtError


@dataclass(frozen=True)
class IKResult:
    q: np.ndarray
    success: bool
    position_error_m: float
    rotation_error_rad: float
    iterations: int
    restarts: int


def pose_error(X_target: np.ndarray, X: np.ndarray) -> np.ndarray:
    """6-vector (dp, dtheta) in world axes taking X to X_target."""
    dp = X_target[:3, 3] - X[:3, 3]
    dR = X_target[:3, :3] @ X[:3, :3].T
    return np.concatenate([dp, pin.log3(dR)])


class Kinematics:
    """FK, frame Jacobians and IK of one arm.

    Args:
        mjcf: robot-only MJCF file (its first body at identity), or a URDF.
        joints: the arm's joint names, in command order.
        tool: the tool frame (an MJCF site or body name).
        X_WB: world pose of the robot's root body.
    """

    def __init__(self, mjcf: str, joints: list[str], tool: str, X_WB: np.ndarray | None = None):
        try:
            full = pin.buildModelFromUrdf(mjcf) if mjcf.endswith(".urdf") else pin.buildModelFromMJCF(mjcf)
        except Exception as e:  # noqa: BLE001 - Pinocchio raises plain RuntimeErrors
            raise VtbtError(f"Pinocchio cannot load {mjcf}: {e}") from None
        names = [full.names[i] for i in range(1, full.njoints)]
        missing = [j for j in joints if j not in names]
        if missing:
            raise VtbtError(f"{mjcf}: no joint(s) {', '.join(missing)} (joints: {', '.join(names)})")
        lock = [full.getJointId(n) for n in names if n not in joints]
        self.model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        order = [self.model.names[i] for i in range(1, self.model.njoints)]
        if order != list(joints):
            raise VtbtError(f"{mjcf}: arm joints must be listed in chain order {order}, got {list(joints)}")
        if not self.model.existFrame(tool):
            raise VtbtError(f"{mjcf}: no tool frame '{tool}' (a site or body)")
        self.data = self.model.createData()
        self.tool_id = self.model.getFrameId(tool)
        self.joints = list(joints)
        self.nq = self.model.nq
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()
        self.X_WB = np.eye(4) if X_WB is None else np.asarray(X_WB, float)
        self._X_WB = pin.SE3(self.X_WB)
        self._R_WB = self.X_WB[:3, :3]
        self._base_is_identity = bool(np.allclose(self.X_WB, np.eye(4), atol=1e-15))

    # -- forward ------------------------------------------------------------------------------
    def fk(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        """World pose of the tool (or ``frame``) at joint positions ``q``."""
        fid = self.tool_id if frame is None else self.model.getFrameId(frame)
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        return (self._X_WB * self.data.oMf[fid]).homogeneous

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """6 x n Jacobian of the tool, world-aligned axes (linear rows first)."""
        q = np.asarray(q, float)
        J = pin.computeFrameJacobian(self.model, self.data, q, self.tool_id, pin.LOCAL_WORLD_ALIGNED)
        R = self._R_WB
        return np.vstack([R @ J[:3], R @ J[3:]])

    def fk_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tool pose and Jacobian in one pass (the control loop's and IK's call)."""
        J = pin.computeFrameJacobian(self.model, self.data, q, self.tool_id, pin.LOCAL_WORLD_ALIGNED)
        X = pin.updateFramePlacement(self.model, self.data, self.tool_id).homogeneous
        if self._base_is_identity:
            return X, J
        R = self._R_WB
        return self.X_WB @ X, np.vstack([R @ J[:3], R @ J[3:]])

    def within_limits(self, q: np.ndarray, margin: float = 0.0) -> bool:
        return bool(np.all(q >= self.lower + margin) and np.all(q <= self.upper - margin))

    # -- inverse ------------------------------------------------------------------------------
    def ik(
        self,
        X_WT: np.ndarray,
        q0: np.ndarray | None = None,
        *,
        tol_m: float = 1e-4,
        tol_rad: float = 1e-3,
        max_iters: int = 60,
        restarts: int = 8,
        damping: float = 0.05,
        seed: int = 0,
        posture: np.ndarray | None = None,
    ) -> IKResult:
        """Joint positions that put the tool at ``X_WT``, within joint limits.

        Starts from ``q0`` (the current configuration, so solutions stay close), then from
        seeded random configurations. Returns the best attempt with ``success`` False if none
        converged.
        """
        X_WT = np.asarray(X_WT, float)
        # solve in the base frame: the target moves there once, the loop needs no world transforms
        X_BT = X_WT if self._base_is_identity else np.linalg.inv(self.X_WB) @ X_WT
        p_t, R_t = X_BT[:3, 3].copy(), X_BT[:3, :3].copy()
        lo, hi = self.lower, self.upper
        span_lo = np.maximum(lo, -np.pi)
        span_hi = np.minimum(hi, np.pi)
        rng = np.random.default_rng(seed)
        start = np.clip(np.asarray(q0, float), lo, hi) if q0 is not None else 0.5 * (span_lo + span_hi)
        best: IKResult | None = None
        total = 0
        eye6 = np.eye(6)
        e = np.empty(6)
        model, data, fid, LWA = self.model, self.data, self.tool_id, pin.LOCAL_WORLD_ALIGNED
        jac, place, log3, solve = pin.computeFrameJacobian, pin.updateFramePlacement, pin.log3, np.linalg.solve
        sqrt = math.sqrt
        for attempt in range(restarts + 1):
            q = start if attempt == 0 else rng.uniform(span_lo, span_hi)
            for it in range(max_iters):
                J = jac(model, data, q, fid, LWA)  # runs the forward kinematics too
                M = place(model, data, fid)
                e[:3] = p_t - M.translation
                e[3:] = log3(R_t @ M.rotation.T)
                pe = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
                re = sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5])
                total += 1
                if pe < tol_m and re < tol_rad:
                    return IKResult(q, True, pe, re, total, attempt)
                lam = damping * min(1.0, pe + re)  # Levenberg-style: damped far away, Gauss-Newton near
                dq = J.T @ solve(J @ J.T + lam * eye6, e)
                if posture is not None:  # secondary task in the nullspace
                    N = np.eye(self.nq) - np.linalg.pinv(J) @ J
                    dq += N @ (0.1 * (posture - q))
                step = sqrt(float(dq @ dq))
                if step > 0.5:
                    dq *= 0.5 / step
                q = np.minimum(np.maximum(q + dq, lo), hi)
            if best is None or pe + re < best.position_error_m + best.rotation_error_rad:
                best = IKResult(q, False, pe, re, total, attempt)
        assert best is not None
        return best
