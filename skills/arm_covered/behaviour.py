"""The enclosing's outcome as the robot can see it: is the free hanger arm behind the shirt?

After a walk that hung the shirt, the free arm is inside it and the shirt's shoulder lies over the
arm in a camera's view from the front; after one that missed, the arm is bare (measured on the
hanging station: the arm stays in front of the shirt for the whole walk). The hanger's pose is
known (the other hand holds it), so the arm's pixels are too; a frame taken while the arm was
surely bare (before the grasp) is the reference they are compared with. Unlike ``verify_hanging``
this uses only what a real robot has, so a tree may act on it. As a guard beside the walk
(``after_z_m``), it judges once the tool has risen that high (the collar has then passed the tip:
measured, the outcome is decided there, ~45 s before the release) and fails the walk early if the
arm is still bare, so that the tree can lower the shirt and walk again.
"""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.perception.arm_view import ArmView, arm_view
from vtbt.robot.interfaces import Arm, Camera


@register_skill("arm_covered")
class ArmCovered(PartSkill):
    """SUCCESS when cloth hides at least ``min_covered`` of the arm's judged points; FAILURE when
    the arm is seen bare, or when something else blocks the whole view (nothing to judge). With
    ``after_z_m`` set: RUNNING until the tool has been that high for ``delay_s`` and the arm can be
    seen, then FAILURE if bare and RUNNING for good if covered (a guard beside the walk)."""

    part_param = "camera"
    part_kind = Camera
    params = {
        "camera": Param("str", "front", "RGB-D camera in front of the hanger"),
        "min_covered": Param("float", 0.5, "fraction of the arm's judged points that must be under cloth", range=(0.0, 1.0)),
        "colour_tol": Param("float", 25.0, "mean colour change (0-255) that means cloth over the arm", range=(0.0, 255.0)),
        "near_m": Param("float", 0.06, "a point this much nearer than the arm is hidden by something else (the robot)", range=(0.0, 1.0)),
        "after_z_m": Param("float", 0.0, "guard: judge once the tool is this high (world z, m); 0: judge at once", range=(0.0, None)),
        "delay_s": Param("float", 1.0, "guard: and has stayed there this long", range=(0.0, None)),
        "arm": Param("str", "arm", "guard: the arm whose tool height is watched"),
    }
    inputs = {
        "root": Port("vec3", "the free arm's inner end, world m (the hanger's centre)"),
        "tip": Port("vec3", "the free arm's tip, world m"),
        "reference": Port("any", "a CameraFrame from the same camera while the arm was bare (look_at's frame)"),
    }
    outputs = {"covered": Port("float", "fraction of the arm's judged points under cloth (not written if none could be judged)")}

    def setup(self, **kwargs) -> None:
        super().setup(**kwargs)
        self.arm = self.ctx.robot.part(self.p["arm"], Arm) if self.p["after_z_m"] > 0 else None

    def initialise(self) -> None:
        super().initialise()
        self.since: float | None = None
        self.judged = False

    def update(self) -> Status:
        if self.arm is None:
            return self.judge()
        # a guard: wait for the rise, judge once (and not while the view is blocked)
        if self.judged:
            return Status.RUNNING
        if float(self.arm.fk()[2, 3]) < self.p["after_z_m"]:
            self.since = None
            return Status.RUNNING
        self.since = self.clock_s() if self.since is None else self.since
        if self.clock_s() - self.since < self.p["delay_s"]:
            return Status.RUNNING
        view = self.look()
        if isinstance(view, str):
            return self.fail(view)
        if view.judged == 0:
            return Status.RUNNING  # the robot blocks the view: look again next tick
        if self.verdict(view) is Status.FAILURE:
            return Status.FAILURE
        self.judged = True  # covered: the walk goes on, watched no more
        return Status.RUNNING

    def judge(self) -> Status:
        view = self.look()
        if isinstance(view, str):
            return self.fail(view)
        if view.judged == 0:
            return self.fail("the free arm is hidden from the camera by something other than the shirt")
        return self.verdict(view)

    def look(self) -> ArmView | str:
        """The arm as the camera sees it now, or why it cannot be judged."""
        f, ref = self.part.capture(depth=True), self.read("reference")
        if f.depth_m is None:
            return f"camera '{self.p['camera']}' gives no depth"
        if getattr(ref, "rgb", None) is None or ref.rgb.shape != f.rgb.shape or not np.allclose(ref.X_WC, f.X_WC, atol=1e-3):
            return "the reference is not a frame of this camera from where it is now"
        return arm_view(f.rgb, f.depth_m, ref.rgb, f.K, f.X_WC, np.asarray(self.read("root"), float),
                        np.asarray(self.read("tip"), float), colour_tol=self.p["colour_tol"], near_m=self.p["near_m"])

    def verdict(self, view: ArmView) -> Status:
        self.write("covered", view.covered)
        if view.covered < self.p["min_covered"]:
            return self.fail(f"the free arm is bare: {view.covered:.0%} of it behind the shirt")
        return Status.SUCCESS
