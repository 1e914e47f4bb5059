"""Plain typed messages between skills' robot interfaces and a backend's control loop.

Commands go down, states come up; nothing here holds a reference to a simulator or a driver,
so the same messages can cross a process boundary to a hardware control loop.
Poses are 4x4 homogeneous matrices named with monograms: ``X_WT`` is the tool T in world W.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


# ------------------------------------------------------------------------------------ states
@dataclass(frozen=True)
class ArmState:
    stamp_s: float
    q: np.ndarray  # joint positions, rad
    dq: np.ndarray  # joint velocities, rad/s
    tau: np.ndarray  # commanded joint torques, N m
    X_WT: np.ndarray  # tool pose in world
    F_T: np.ndarray  # estimated external wrench on the tool, world-aligned (fx fy fz tx ty tz), N and N m
    fault: str = ""  # the last guard that stopped the arm, "" when none


@dataclass(frozen=True)
class GripperState:
    stamp_s: float
    width_m: float  # distance between the pads
    speed_m_s: float
    force_n: float  # grip force applied (per finger, along the closing direction)
    object_held: bool  # fingers stopped against something wider than min_object_m


@dataclass(frozen=True)
class CameraFrame:
    stamp_s: float
    rgb: np.ndarray  # H x W x 3 uint8
    depth_m: np.ndarray | None  # H x W float32 metres along the optical axis, None if not captured
    K: np.ndarray  # 3x3 intrinsics (pixels)
    X_WC: np.ndarray  # camera pose in world; optical frame: x right, y down, z forward
    segmentation: np.ndarray | None = None  # H x W int32 object ids, -1 = nothing
    objects: dict[int, str] = field(default_factory=dict)  # object id -> name (bodies; flexes as "flex:NAME")
    regions: dict[str, np.ndarray] = field(default_factory=dict)  # labelled cloth region -> H x W bool mask


@dataclass(frozen=True)
class TactileFrame:
    """An optical tactile sensor reading (GelSight-like); simulated in the senses layer."""

    stamp_s: float
    image: np.ndarray  # H x W x 3 uint8
    markers_px: np.ndarray  # M x 2 marker positions
    marker_disp_px: np.ndarray  # M x 2 displacement from the unloaded pad
    normal_force_n: float
    shear_force_n: np.ndarray  # 2, in the pad plane
    contact: bool


@dataclass(frozen=True)
class TouchArray:
    """Binary touch sensors of a hand (e.g. 20 sites thresholded at 0.01 N)."""

    stamp_s: float
    touched: np.ndarray  # N bool
    force_n: np.ndarray  # N float, before thresholding
    names: tuple[str, ...] = ()


# ---------------------------------------------------------------------------------- commands
@dataclass(frozen=True)
class JointMove:
    q_goal: np.ndarray
    speed_scale: float = 1.0


LINEAR_SETTLE_TIMEOUT_S = 3.0  # a linear move's default time to settle after its timed motion
LINEAR_SETTLE_RAD = float(np.radians(1.0))  # 1 deg: the rotational band of a settle, strict or within a tolerance


@dataclass(frozen=True)
class LinearMove:
    """The arm has ``settle_timeout_s`` after the timed motion to settle within 1 mm, 1 deg, else
    the move aborts. ``tolerance_m``: a pose it has not settled at by then (a load drags or rocks the
    tool, e.g. a held shirt) counts as reached if it stayed within this and ``tolerance_rad`` for the
    last second; None: strict."""

    X_WT_goal: np.ndarray
    speed_m_s: float = 0.1
    speed_rad_s: float = 0.5
    tolerance_m: float | None = None
    settle_timeout_s: float = LINEAR_SETTLE_TIMEOUT_S
    tolerance_rad: float = LINEAR_SETTLE_RAD


@dataclass(frozen=True)
class ImpedanceHold:
    X_WT_target: np.ndarray
    stiffness: tuple[float, float] | None = None  # (translational N/m, rotational N m/rad)


@dataclass(frozen=True)
class StreamTarget:
    """A moving impedance target, refreshed by the caller faster than the watchdog period."""

    X_WT_target: np.ndarray


@dataclass(frozen=True)
class Stop:
    reason: str = "stop requested"


@dataclass(frozen=True)
class GripperMove:
    width_m: float
    speed_m_s: float
    force_n: float


@dataclass
class MotionStatus:
    """What the control loop reports about one command; a skill polls it from ``update()``."""

    state: str = "running"  # running | succeeded | aborted
    reason: str = ""
    progress: float = 0.0  # 0..1 of the planned duration
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def done(self) -> bool:
        return self.state != "running"


@dataclass(frozen=True)
class LatchState:
    """Switchable attachments of a scene (rail hooks holding a garment)."""

    stamp_s: float
    names: tuple[str, ...]
    engaged: tuple[bool, ...]


@dataclass(frozen=True)
class ClothLockState:
    """Whether a gripper holds cloth by a pinch lock, and where (simulated cloth grasp)."""

    stamp_s: float
    locked: bool
    vertex: int = -1  # cloth vertex held, -1 when none
    pinch_force_n: float = 0.0  # smaller of the two pads' normal forces on the cloth at the last check
    slipped: bool = False  # the last pinch let go because the cloth outpulled its friction (not opened); cleared when the fingers reopen


@dataclass(frozen=True)
class TruthFrame:
    """Ground truth of a simulated scene (a motion-capture stand-in): world positions, metres."""

    stamp_s: float
    points: dict[str, np.ndarray]  # named body -> (3,)
    vertices: dict[str, np.ndarray]  # flex name -> (N, 3)
    labels: dict[str, np.ndarray]  # labelled region -> vertex ids (of the scene's cloth)
    episode: dict[str, Any] = field(default_factory=dict)  # what the episode randomiser chose
