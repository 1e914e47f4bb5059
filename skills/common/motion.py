"""A skill that starts one robot motion and polls it: the shape of every motion skill.

``start()`` sends the command when the node activates and returns the MotionStatus; ``update()``
reports RUNNING while it runs, SUCCESS when the control loop says it succeeded, FAILURE with the
control loop's reason (a guard, a goal not reached) or on timeout. Halting the node (a
higher-priority branch, Ctrl-C) stops the part.
"""

from __future__ import annotations

import math
from typing import Any

from py_trees.common import Status

from vtbt.bt.ports import Param
from vtbt.bt.skill import Skill
from vtbt.errors import VtbtError
from vtbt.robot.messages import MotionStatus


def robot_of(skill: Skill) -> Any:
    """The run's robot; a tree run without one (no ``--robot``, no ``robot:``) is told how to give it."""
    robot = skill.ctx.robot
    if robot is None:
        raise VtbtError(f"skill '{skill.skill_name}' needs a robot: run with --robot or set 'robot:' in the tree")
    return robot


def settling_params() -> dict[str, Param]:
    """Params of a skill whose linear moves carry a held cloth: its pull can hold the arm a few
    millimetres off a waypoint, rocking, where a strict settle would abort the whole motion."""
    return {
        "waypoint_tolerance_m": Param("float", 0.003, "a waypoint the arm has not settled at by waypoint_timeout_s "
                                      "(the shirt drags or rocks it) counts as reached if the arm stayed within this "
                                      "for the last second; else the motion aborts", range=(0.001, 0.02)),
        "waypoint_tolerance_deg": Param("float", 1.0, "... and within this of the waypoint's orientation (a stiff "
                                        "shirt's pull also turns the tool)", range=(0.5, 10.0)),
        "waypoint_timeout_s": Param("float", 5.0, "time to settle at a waypoint after the motion (the shirt's pull "
                                    "can hold the arm 2 cm back and then let it go with a jerk)", range=(0.5, 30.0)),
    }


def settling(p: dict[str, Any]) -> dict[str, float]:
    """``move_linear``'s settle arguments from those params (none where the skill has none: strict)."""
    out = {k: p[n] for n, k in (("waypoint_tolerance_m", "tolerance_m"), ("waypoint_timeout_s", "settle_timeout_s"))
           if n in p}
    if "waypoint_tolerance_deg" in p:
        out["tolerance_rad"] = math.radians(p["waypoint_tolerance_deg"])
    return out


class PartSkill(Skill):
    """A skill that uses one robot part, named by a param, checked against an interface at setup."""

    part_param = "arm"  # the param naming the robot part this skill uses
    part_kind: Any = None  # the interface it must satisfy

    def setup(self, **kwargs: Any) -> None:
        self.part = robot_of(self).part(self.p[self.part_param], self.part_kind)


class MotionSkill(PartSkill):
    def start(self) -> MotionStatus:
        raise NotImplementedError

    def finished(self, status: MotionStatus) -> None:
        """Write outputs after SUCCESS."""

    def initialise(self) -> None:
        super().initialise()
        self.error = ""
        self.motion: MotionStatus | None = None
        self.deadline = self.clock_s() + self.p["timeout_s"]
        try:
            self.motion = self.start()
        except VtbtError as e:  # an unreachable pose, a plan outside the limits
            self.error = str(e)

    def update(self) -> Status:
        if self.error:
            return self.fail(self.error)
        st = self.motion
        if st.state == "running":
            if self.clock_s() > self.deadline:
                self.part.stop()
                return self.fail(f"timed out after {self.p['timeout_s']:g} s ({st.progress:.0%} done)")
            return Status.RUNNING
        if st.state == "succeeded":
            self.finished(st)
            return Status.SUCCESS
        return self.fail(st.reason)

    def terminate(self, new_status: Status) -> None:
        if new_status is Status.INVALID and self.motion is not None and self.motion.state == "running":
            self.part.stop()
