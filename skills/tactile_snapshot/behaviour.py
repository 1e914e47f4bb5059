from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.robot.interfaces import TactileSensor


@register_skill("tactile_snapshot")
class TactileSnapshot(PartSkill):
    """Write the pad's current image and normal force; SUCCESS. Take it with empty fingers to get
    the reference that contact and SSIM are measured against."""

    part_param = "pad"
    part_kind = TactileSensor

    params = {"pad": Param("str", "left_pad", "tactile part")}
    outputs = {
        "image": Port("image", "H x W x 3 tactile image"),
        "normal_force_n": Port("float", "normal force on the pad"),
    }

    def update(self) -> Status:
        f = self.part.read()
        self.write("image", f.image)
        self.write("normal_force_n", float(f.normal_force_n))
        return Status.SUCCESS
