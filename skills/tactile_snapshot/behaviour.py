from typing import Any

from py_trees.common import Status

from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill
from vtbt.errors import VtbtError
from vtbt.robot.interfaces import TactileSensor


@register_skill("tactile_snapshot")
class TactileSnapshot(Skill):
    """Write the pad's current image and normal force; SUCCESS. Take it with empty fingers to get
    the reference that contact and SSIM are measured against."""

    params = {"pad": Param("str", "left_pad", "tactile part")}
    outputs = {
        "image": Port("image", "H x W x 3 tactile image"),
        "normal_force_n": Port("float", "normal force on the pad"),
    }

    def setup(self, **kwargs: Any) -> None:
        if self.ctx.robot is None:
            raise VtbtError("skill 'tactile_snapshot' needs a robot with a tactile pad")
        self.pad = self.ctx.robot.part(self.p["pad"], TactileSensor)

    def update(self) -> Status:
        f = self.pad.read()
        self.write("image", f.image)
        self.write("normal_force_n", float(f.normal_force_n))
        return Status.SUCCESS
