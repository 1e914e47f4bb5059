import numpy as np

from skills.common.motion import MotionSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.errors import VtbtError
from vtbt.robot.interfaces import Arm


@register_skill("move_joints")
class MoveJoints(MotionSkill):
    """Move the arm to joint positions ``q`` (rad) along a time-optimal jerk-limited path.

    Without ``q`` wired, goes to the arm's configured home. SUCCESS at the goal; FAILURE if a
    guard stops the arm, the goal is outside the joint limits, or on timeout.
    """

    part_kind = Arm
    params = {
        "arm": Param("str", "arm", "robot part to move"),
        "speed_scale": Param("float", 1.0, "fraction of the joint velocity limits", range=(0.01, 1.0)),
        "timeout_s": Param("float", 20.0, "FAILURE if not there by then", range=(0.0, None)),
    }
    inputs = {"q": Port("joints", "goal joint positions, rad", default=None)}
    outputs = {"q_reached": Port("joints", "joint positions at the end")}

    def start(self):
        q = self.read("q")
        if q is None:
            home = self.part.home
            if home is None:
                raise VtbtError(f"arm '{self.p['arm']}' has no home configured; wire q")
            q = home
        return self.part.move_joints(np.asarray(q, float), self.p["speed_scale"])

    def finished(self, status) -> None:
        self.write("q_reached", self.part.state().q)
