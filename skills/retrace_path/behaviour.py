"""Undo a walk by walking it backwards: the way back to where it started is the way that came,
known to be free (through the hanger's arms, a straight line back is not). The enclosing tree uses
it when the collar missed the free tip: lowered back along its path, the held shirt hangs about as
it did at the grasp and the walk can be tried again.
"""

from __future__ import annotations

from typing import Iterator

import numpy as np

from skills.common.motion import PartSkill, settling, settling_params
from skills.common.poses import pose
from skills.common.stepwise import StepwiseSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.errors import VtbtError
from vtbt.robot.interfaces import Arm


def back_along(points: np.ndarray, step_m: float) -> np.ndarray:
    """The points from the last to the first, thinned so that consecutive ones are at least
    ``step_m`` apart (the first point is always kept: the walk ends where the path began)."""
    out = [points[-1]]
    for p in points[-2::-1]:
        if np.linalg.norm(p - out[-1]) >= step_m:
            out.append(p)
    if np.linalg.norm(out[-1] - points[0]) > 1e-9:
        out.append(points[0])
    return np.array(out)


@register_skill("retrace_path")
class RetracePath(StepwiseSkill, PartSkill):
    """Move the tool back along ``trajectory`` (world x, z in the plane ``y = plane_y``, as
    ``force_tracking_enclose`` writes it) to its first point; SUCCESS there."""

    params = {
        "arm": Param("str", "arm", "robot part to move"),
        "plane_y": Param("float", 0.0, "the plane the trajectory lies in (world y, m)", range=(None, None)),
        "rpy_deg": Param("vec3", [0.0, 90.0, 0.0], "tool orientation on the way"),
        "step_m": Param("float", 0.03, "visit the recorded points at least this far apart", range=(0.001, 0.5)),
        "speed_m_s": Param("float", 0.05, "speed between points", range=(0.001, 0.5)),
        **settling_params(),  # measured on seed 5: lowered back, the shirt held the arm 2.2 mm off a point
        "timeout_s": Param("float", 120.0, "FAILURE if not back by then", range=(0.0, None)),
    }
    inputs = {"trajectory": Port("list", "points reached, world (x, z), first to last")}
    outputs = {"reached": Port("vec3", "where the tool ended (world, m)")}
    part_kind = Arm

    def steps(self) -> Iterator[None]:
        pts = np.asarray(self.read("trajectory"), float)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) == 0:
            raise VtbtError(f"trajectory must be a list of (x, z) points, got shape {pts.shape}")
        for x, z in back_along(pts, self.p["step_m"]):
            yield from self.wait(self.part.move_linear(pose(np.array([x, self.p["plane_y"], z]), self.p["rpy_deg"]),
                                                       speed_m_s=self.p["speed_m_s"], **settling(self.p)))

    def finished(self, ok: bool) -> None:
        self.write("reached", [float(v) for v in self.part.fk()[:3, 3]])

    def stop_motion(self, reason: str) -> None:
        self.part.stop(reason)
