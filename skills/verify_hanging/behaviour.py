"""The T-shirt paper's success test, on the scene's ground truth (a motion-capture stand-in).

Success means that, after release, the neckline encloses the hanger and the shirt hangs on both
arms: each arm is inside the shirt (cloth in front, behind and above it, see
:mod:`vtbt.perception.enclosure`) and no part of the shirt has dropped below ``min_height_m``.
The ground-truth part names the hanger's centre and tips (``hanger``, ``left_tip``,
``right_tip``) and labels the shirt's ``faces``.
"""

from __future__ import annotations

from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.perception.enclosure import arm_enclosure
from vtbt.robot.interfaces import SceneTruth


@register_skill("verify_hanging")
class VerifyHanging(PartSkill):
    """SUCCESS when the shirt encloses both hanger arms and hangs above ``min_height_m``."""

    part_param = "truth"
    part_kind = SceneTruth
    params = {
        "truth": Param("str", "truth", "ground-truth part of the simulated scene"),
        "flex": Param("str", "shirt", "the garment's flex"),
        "min_height_m": Param("float", 0.15, "FAILURE if any shirt vertex is lower (it fell off)", range=(None, None)),
    }
    outputs = {
        "left_enclosed": Port("bool", "the free (left) arm is inside the shirt"),
        "right_enclosed": Port("bool", "the inserted (right) arm is still inside"),
        "lowest_m": Port("float", "height of the shirt's lowest point"),
    }

    def update(self) -> Status:
        t = self.part.read()
        if self.p["flex"] not in t.vertices or "faces" not in t.labels:
            return self.fail(f"truth part has no flex '{self.p['flex']}' with labelled faces")
        V, F = t.vertices[self.p["flex"]], t.labels["faces"]
        left = arm_enclosure(V, F, t.points["hanger"], t.points["left_tip"])
        right = arm_enclosure(V, F, t.points["hanger"], t.points["right_tip"])
        lowest = float(V[:, 2].min())
        self.write("left_enclosed", left.enclosed)
        self.write("right_enclosed", right.enclosed)
        self.write("lowest_m", lowest)
        if lowest < self.p["min_height_m"]:
            return self.fail(f"the shirt hangs down to {lowest:.3f} m (< {self.p['min_height_m']:g}): it came off")
        if not (left.enclosed and right.enclosed):
            return self.fail(f"hanger arms inside the shirt: left {left.fraction:.0%}, right {right.fraction:.0%}")
        return Status.SUCCESS
