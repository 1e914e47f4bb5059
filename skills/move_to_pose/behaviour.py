import numpy as np

from skills.common.motion import MotionSkill
from skills.common.poses import pose
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.errors import VtbtError
from vtbt.robot.interfaces import Arm


@register_skill("move_to_pose")
class MoveToPose(MotionSkill):
    """Move the tool to ``pose``, or to ``position`` + ``rpy_deg`` (+ ``offset``), in world.

    ``linear: false`` solves IK (Pinocchio, restarts, joint limits) and runs a jerk-limited joint
    motion; ``linear: true`` moves the tool along a straight line under Cartesian impedance.
    SUCCESS within 1 mm / 1 deg; FAILURE when unreachable, stopped by a guard (e.g. the wrench
    limit), or on timeout.
    """

    part_kind = Arm
    params = {
        "arm": Param("str", "arm", "robot part to move"),
        "linear": Param("bool", False, "straight-line tool path instead of a joint motion"),
        "speed_scale": Param("float", 1.0, "fraction of the joint limits (joint motions)", range=(0.01, 1.0)),
        "speed_m_s": Param("float", 0.1, "tool speed of linear motions", range=(0.001, 1.0)),
        "timeout_s": Param("float", 20.0, "FAILURE if not there by then", range=(0.0, None)),
    }
    inputs = {
        "pose": Port("pose", "goal tool pose X_WT (wins over position)", default=None),
        "position": Port("vec3", "goal tool position in world, m", default=None),
        "rpy_deg": Port("vec3", "goal tool roll, pitch, yaw in degrees (default: pointing down)", default=[180.0, 0.0, 0.0]),
        "offset": Port("vec3", "added to the position, m (e.g. [0, 0, 0.1] = 10 cm above)", default=[0.0, 0.0, 0.0]),
    }
    outputs = {"reached": Port("pose", "tool pose at the end"),
               "reached_position": Port("vec3", "tool position at the end (world, m): where a grasp made there is")}

    def goal(self) -> np.ndarray:
        X = self.read("pose")
        if X is not None:
            X = np.array(getattr(X, "homogeneous", X), float)
            X[:3, 3] += np.asarray(self.read("offset"), float)
            return X
        p = self.read("position")
        if p is None:
            raise VtbtError("wire either 'pose' or 'position'")
        return pose(p, self.read("rpy_deg"), self.read("offset"))

    def start(self):
        X = self.goal()
        if self.p["linear"]:
            return self.part.move_linear(X, speed_m_s=self.p["speed_m_s"])
        ik = self.part.ik(X)
        if not ik.success:
            raise VtbtError(f"no IK solution for {np.round(X[:3, 3], 3).tolist()} (best: {ik.position_error_m * 1e3:.1f} mm,"
                            f" {np.degrees(ik.rotation_error_rad):.1f} deg off)")
        return self.part.move_joints(ik.q, self.p["speed_scale"])

    def finished(self, status) -> None:
        X = self.part.fk()
        self.write("reached", X)
        self.write("reached_position", np.array(X, float)[:3, 3])
