"""The safety margin of the T-shirt paper (Table I): how far the collar's end reaches past the
free hanger tip at the moment the gripper comes up to the height of the hanger's bottom. A large
margin means the hole is wide open when the tip goes in.

It is a measurement, not a control: run it beside the enclosing motion (``parallel`` with
``success: one``); it stays RUNNING and writes ``margin_m`` once, when the tool first reaches
``height_m`` (default: the free tip's height). From then on, every tick, it also writes
``free_arm_inside``: how much of the free arm is already inside the shirt the gripper still holds
(:func:`vtbt.perception.enclosure.arm_enclosure`); when the walk ends and halts it, that is the
shirt as it is let go. Measured on four runs of the medium shirt: the two that hung had the arm
inside from the moment the collar passed the tip to the release, the two that failed never.
``collar_at_top`` says how the collar passed the free arm when the tool was highest
(:func:`vtbt.perception.enclosure.collar_pass`: inside, short, behind, in front, ...): it tells a
walk that fell short from one that took the collar past the tip on the wrong side. It costs ~5 ms
a tick (the verify test's ray casts). Ground truth only (simulation, or motion capture).
"""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.perception.enclosure import arm_enclosure, collar_pass, safety_margin
from vtbt.robot.interfaces import SceneTruth


@register_skill("collar_margin")
class CollarMargin(PartSkill):
    """RUNNING; writes ``margin_m`` when the tool first rises to the hanger's bottom, then ``free_arm_inside`` every tick."""

    part_param = "truth"
    part_kind = SceneTruth
    params = {
        "truth": Param("str", "truth", "ground-truth part of the simulated scene"),
        "flex": Param("str", "shirt", "the garment's flex"),
        "height_m": Param("float", 0.0, "tool height that triggers the measurement; 0: the free tip's height",
                          range=(None, None)),
    }
    outputs = {
        "margin_m": Port("float", "collar end past the free tip (m; negative: short of it)"),
        "free_arm_inside": Port("float", "fraction of the free arm inside the held shirt (cloth in front, behind and above), "
                                "at the latest tick"),
        "collar_at_top": Port("str", "how the collar passed the free arm when the tool was highest (inside, short, "
                              "behind, in front, under, partly, clear)"),
    }

    def initialise(self) -> None:
        self.done = False
        self.top_z = -np.inf

    def update(self) -> Status:
        t = self.part.read()
        if not {"neckline", "faces"} <= set(t.labels) or self.p["flex"] not in t.vertices:
            return self.fail(f"truth part has no flex '{self.p['flex']}' with a labelled neckline and faces")
        V = t.vertices[self.p["flex"]]
        tip = np.asarray(t.points["left_tip"], float)
        z = float(t.points["tcp"][2])
        collar = V[np.asarray(t.labels["neckline"])]
        if not self.done:
            height = self.p["height_m"] or float(tip[2])
            if z < height:
                return Status.RUNNING
            self.write("margin_m", safety_margin(collar, tip))
            self.done = True
        inside = arm_enclosure(V, t.labels["faces"], t.points["hanger"], tip)
        self.write("free_arm_inside", inside.fraction)
        if z > self.top_z + 0.002:  # 2 mm higher: not the tool rocking along the top of its path
            self.top_z = z
            self.write("collar_at_top", collar_pass(inside, safety_margin(collar, tip)))
        return Status.RUNNING
