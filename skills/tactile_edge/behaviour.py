import numpy as np
from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.perception.tactile import contact_mask, edge_pose, ssim
from vtbt.robot.interfaces import TactileSensor


@register_skill("tactile_edge")
class TactileEdge(PartSkill):
    """Compare the pad's image with the empty-pad ``reference``: SSIM, contact region, edge pose.

    SUCCESS with the outputs written; FAILURE only when ``require_edge`` is set and no straight edge
    crosses the pad (no cloth, or the pad is fully covered).
    """

    part_param = "pad"
    part_kind = TactileSensor

    params = {
        "pad": Param("str", "left_pad", "tactile part"),
        "m_per_px": Param("float", 0.0143 / 240, "pad resolution (GelSight Mini: 14.3 mm over 240 rows)",
                          range=(1e-7, 1e-2)),
        "threshold": Param("float", 12.0, "colour change that counts as contact, 8-bit levels", range=(1.0, 255.0)),
        "require_edge": Param("bool", False, "FAILURE when no edge is found"),
    }
    inputs = {"reference": Port("image", "the empty pad's image (tactile_snapshot)")}
    outputs = {
        "ssim": Port("float", "structural similarity to the reference (1 = unchanged)"),
        "contact": Port("bool", "any contact region"),
        "contact_fraction": Port("float", "share of the pad in contact"),
        "edge_found": Port("bool", "a straight edge crosses the pad"),
        "edge_offset_m": Port("float", "edge distance from the pad centre along the finger (+ toward the tip)"),
        "edge_angle_deg": Port("float", "edge angle to the across-finger axis"),
    }

    def update(self) -> Status:
        ref = self.read("reference")
        img = self.part.read().image
        mask = contact_mask(img, ref, self.p["threshold"])
        e = edge_pose(mask, self.p["m_per_px"])
        self.write("ssim", ssim(ref, img))
        self.write("contact", bool(mask.any()))
        self.write("contact_fraction", float(mask.mean()))
        self.write("edge_found", e.found)
        self.write("edge_offset_m", float(e.offset_m))
        self.write("edge_angle_deg", float(np.degrees(e.angle_rad)))
        if self.p["require_edge"] and not e.found:
            return self.fail(f"no edge in the pad (contact over {mask.mean():.0%} of it)")
        return Status.SUCCESS
