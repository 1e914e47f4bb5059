from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.robot.interfaces import Camera


@register_skill("look_at")
class LookAt(PartSkill):
    """Capture one frame from ``camera``; SUCCESS with the image, depth and intrinsics written."""

    part_param = "camera"
    part_kind = Camera

    params = {
        "camera": Param("str", "camera", "robot part"),
        "depth": Param("bool", True, "also capture depth (metres)"),
    }
    outputs = {
        "rgb": Port("image", "H x W x 3 uint8"),
        "depth_m": Port("image", "H x W float32, metres along the optical axis"),
        "frame": Port("any", "the whole CameraFrame (intrinsics K, pose X_WC, stamp)"),
    }

    def update(self) -> Status:
        f = self.part.capture(depth=self.p["depth"])
        self.write("rgb", f.rgb)
        if f.depth_m is not None:
            self.write("depth_m", f.depth_m)
        self.write("frame", f)
        return Status.SUCCESS
