from py_trees.common import Status

from skills.common.motion import MotionSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.robot.interfaces import Gripper


@register_skill("close_gripper")
class CloseGripper(MotionSkill):
    """Close with ``force_n`` per finger until the fingers stall on an object.

    SUCCESS when an object is held (stalled, pressing, wider than the gripper's minimum);
    FAILURE when the fingers close on nothing, or on timeout.
    """

    part_param = "gripper"
    part_kind = Gripper
    params = {
        "gripper": Param("str", "gripper", "robot part"),
        "force_n": Param("float", 40.0, "grip force per finger", range=(0.0, None)),
        "speed_m_s": Param("float", 0.05, "closing speed", range=(0.001, 1.0)),
        "timeout_s": Param("float", 5.0, "FAILURE if nothing is held by then", range=(0.0, None)),
        "expect_object": Param("bool", True, "false: SUCCESS once the fingers stop, held or not (cloth: let "
                               "the tactile pads confirm)"),
    }
    outputs = {
        "width_m": Port("float", "opening when the object was held"),
        "held": Port("bool", "whether an object is held"),
    }

    def start(self):
        return self.part.grasp(self.p["force_n"], self.p["speed_m_s"])

    def update(self) -> Status:
        st = self.motion
        if not self.p["expect_object"] and st is not None and st.info.get("closed_empty"):
            self.finished(st)  # closed fully: for thin cloth that is a grasp too
            return Status.SUCCESS
        return super().update()

    def finished(self, status) -> None:
        st = self.part.state()
        self.write("width_m", st.width_m)
        self.write("held", st.object_held)
