from skills.common.motion import MotionSkill
from vtbt.bt.ports import Param
from vtbt.bt.registry import register_skill
from vtbt.robot.interfaces import Gripper


@register_skill("open_gripper")
class OpenGripper(MotionSkill):
    """Open the gripper to ``width_m`` (default: fully). SUCCESS when there; FAILURE on timeout."""

    part_param = "gripper"
    part_kind = Gripper
    params = {
        "gripper": Param("str", "gripper", "robot part"),
        "width_m": Param("float", -1.0, "opening, m; -1 = fully open", range=(-1.0, None)),
        "speed_m_s": Param("float", 0.1, "finger speed", range=(0.001, 1.0)),
        "timeout_s": Param("float", 5.0, "FAILURE if not open by then", range=(0.0, None)),
    }

    def start(self):
        w = self.p["width_m"]
        if w < 0:
            return self.part.open(self.p["speed_m_s"])
        return self.part.close_to(w, self.p["speed_m_s"])
