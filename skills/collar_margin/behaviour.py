"""The safety margin of the T-shirt paper (Table I): how far the collar's end reaches past the
free hanger tip at the moment the gripper comes up to the height of the hanger's bottom. A large
margin means the hole is wide open when the tip goes in.

It is a measurement, not a control: run it beside the enclosing motion (``parallel`` with
``success: one``); it stays RUNNING and writes ``margin_m`` once, when the tool first reaches
``height_m`` (default: the free tip's height). Ground truth only (simulation, or motion capture).
"""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.perception.enclosure import safety_margin
from vtbt.robot.interfaces import SceneTruth


@register_skill("collar_margin")
class CollarMargin(PartSkill):
    """RUNNING; writes ``margin_m`` when the tool first rises to the hanger's bottom."""

    part_param = "truth"
    part_kind = SceneTruth
    params = {
        "truth": Param("str", "truth", "ground-truth part of the simulated scene"),
        "flex": Param("str", "shirt", "the garment's flex"),
        "height_m": Param("float", 0.0, "tool height that triggers the measurement; 0: the free tip's height",
                          range=(None, None)),
    }
    outputs = {"margin_m": Port("float", "collar end past the free tip (m; negative: short of it)")}

    def initialise(self) -> None:
        self.done = False

    def update(self) -> Status:
        if self.done:
            return Status.RUNNING
        t = self.part.read()
        if "neckline" not in t.labels or self.p["flex"] not in t.vertices:
            return self.fail(f"truth part has no flex '{self.p['flex']}' with a labelled neckline")
        tip = np.asarray(t.points["left_tip"], float)
        height = self.p["height_m"] or float(tip[2])
        if float(t.points["tcp"][2]) >= height:
            collar = t.vertices[self.p["flex"]][np.asarray(t.labels["neckline"])]
            self.write("margin_m", safety_margin(collar, tip))
            self.done = True
        return Status.RUNNING
