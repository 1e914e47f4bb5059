"""The interfaces skills program against. Backends provide objects that satisfy them.

Every call returns at once: motions are started with a command and polled through the returned
:class:`~vtbt.robot.messages.MotionStatus` (py_trees' rule: ``update()`` never blocks).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from .kinematics import IKResult, Kinematics
from .messages import (LINEAR_SETTLE_RAD, LINEAR_SETTLE_TIMEOUT_S, ArmState, CameraFrame, ClothLockState, GripperState,
                       LatchState, MotionStatus, TactileFrame, TouchArray, TruthFrame)


@runtime_checkable
class Arm(Protocol):
    name: str
    kinematics: Kinematics  # Pinocchio model of this arm, world frame = the backend's world
    home: np.ndarray | None  # the configured home posture, if any

    def state(self) -> ArmState: ...
    def fk(self, q: np.ndarray | None = None) -> np.ndarray: ...
    def jacobian(self, q: np.ndarray | None = None) -> np.ndarray: ...
    def ik(self, X_WT: np.ndarray, q0: np.ndarray | None = None) -> IKResult: ...
    def move_joints(self, q_goal: np.ndarray, speed_scale: float = 1.0) -> MotionStatus: ...
    def move_linear(self, X_WT: np.ndarray, speed_m_s: float = 0.1, speed_rad_s: float = 0.5,
                    tolerance_m: float | None = None, settle_timeout_s: float = LINEAR_SETTLE_TIMEOUT_S,
                    tolerance_rad: float = LINEAR_SETTLE_RAD) -> MotionStatus: ...
    def impedance(self, X_WT: np.ndarray, stiffness: tuple[float, float] | None = None) -> MotionStatus: ...
    def stream(self, X_WT: np.ndarray) -> MotionStatus: ...
    def stop(self, reason: str = "stop requested") -> None: ...
    def wrench(self) -> np.ndarray: ...


@runtime_checkable
class Gripper(Protocol):
    name: str
    max_width_m: float

    def state(self) -> GripperState: ...
    def open(self, speed_m_s: float | None = None) -> MotionStatus: ...
    def close_to(self, width_m: float, speed_m_s: float | None = None, force_n: float | None = None) -> MotionStatus: ...
    def grasp(self, force_n: float | None = None, speed_m_s: float | None = None) -> MotionStatus: ...
    def stop(self) -> None: ...


@runtime_checkable
class Camera(Protocol):
    name: str
    width: int
    height: int

    def capture(self, depth: bool = True) -> CameraFrame: ...


@runtime_checkable
class TactileSensor(Protocol):
    name: str

    def read(self) -> TactileFrame: ...


@runtime_checkable
class TouchSensor(Protocol):
    name: str

    def read(self) -> TouchArray: ...


@runtime_checkable
class Latch(Protocol):
    """Attachments that can be released and engaged (rail hooks holding a gown)."""

    name: str

    def state(self) -> LatchState: ...
    def release(self) -> None: ...
    def engage(self) -> None: ...


@runtime_checkable
class ClothLock(Protocol):
    """Read-only: whether a gripper's pads hold cloth (in MuJoCo a pinch-activated lock)."""

    name: str

    def state(self) -> ClothLockState: ...


@runtime_checkable
class Episode(Protocol):
    """A simulated scene's episode randomiser: a new seeded episode in place (sim only)."""

    name: str

    def reset(self, seed: int) -> dict: ...


@runtime_checkable
class SceneTruth(Protocol):
    """Ground-truth positions of a simulated scene (sim only; a motion-capture stand-in)."""

    name: str

    def read(self) -> TruthFrame: ...
