from py_trees.common import Status

from skills.common.motion import robot_of
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill
from vtbt.robot.interfaces import ClothLock, TactileSensor


@register_skill("cloth_held")
class ClothHeld(Skill):
    """SUCCESS when every listed tactile pad feels contact (normal force above its sensor's contact
    threshold and ``min_force_n``) and every listed cloth lock holds, for ``hold_s`` without a
    break; FAILURE when any is missing at ``timeout_s``.

    For a cloth held between two pads, both pads of a gripper feel it; a gripper that lost the
    cloth (or closed on nothing) has pads that feel nothing.

    With ``watch`` it is a running check beside a motion (in a parallel): once held it stays
    RUNNING while the hold lasts and fails as soon as the hold has been lost for ``grace_s``, so a
    cloth that slips out of the pinch stops the motion then, not after it has walked empty."""

    params = {
        "pads": Param("list", ["left_left_pad", "left_right_pad", "right_left_pad", "right_right_pad"],
                      "tactile parts that must all feel contact"),
        "locks": Param("list", [], "cloth-lock parts that must also report a held cloth (simulation's grasp)"),
        "min_force_n": Param("float", 0.0, "each pad's normal force must also reach this", range=(0.0, None)),
        "hold_s": Param("float", 1.0, "contact must last this long", range=(0.0, None)),
        "timeout_s": Param("float", 3.0, "FAILURE if not established by then", range=(0.0, None)),
        "watch": Param("bool", False, "once held, keep watching: RUNNING while held, FAILURE once lost"),
        "grace_s": Param("float", 0.2, "with watch: a hold lost for less than this (a pad's flicker) is not lost",
                         range=(0.0, None)),
    }
    outputs = {"normal_forces_n": Port("list", "each pad's normal force at the end, N"),
               "slipped": Port("bool", "a lock let go because the cloth outpulled the pinch's friction (not opened)")}

    def setup(self, **kwargs) -> None:
        robot = robot_of(self)
        self.sensors = [robot.part(n, TactileSensor) for n in self.p["pads"]]
        self.locks = [robot.part(n, ClothLock) for n in self.p["locks"]]

    def initialise(self) -> None:
        super().initialise()
        self.t0 = self.clock_s()
        self.since = None
        self.held_since: float | None = None  # watch: when the hold was established
        self.lost_since: float | None = None

    def update(self) -> Status:
        frames = [s.read() for s in self.sensors]
        states = [lk.state() for lk in self.locks]
        now = self.clock_s()
        forces = [round(float(f.normal_force_n), 3) for f in frames]
        lost = [n for n, f in zip(self.p["pads"], frames) if not f.contact or f.normal_force_n < self.p["min_force_n"]]
        lost += [n for n, st in zip(self.p["locks"], states) if not st.locked]
        if self.held_since is not None:
            return self._watch(now, lost, forces, states)
        if not lost:
            self.since = now if self.since is None else self.since
            if now - self.since + 1e-9 >= self.p["hold_s"]:
                self._report(forces, states)
                if not self.p["watch"]:
                    return Status.SUCCESS
                self.held_since = now
        else:
            self.since = None
            if now - self.t0 > self.p["timeout_s"]:
                self._report(forces, states)
                return self.fail(f"not held at {', '.join(lost)} (pad normal forces {forces} N)")
        return Status.RUNNING

    def _watch(self, now: float, lost: list[str], forces: list[float], states: list) -> Status:
        if not lost:
            self.lost_since = None
            return Status.RUNNING
        self.lost_since = now if self.lost_since is None else self.lost_since
        if now - self.lost_since + 1e-9 < self.p["grace_s"]:
            return Status.RUNNING
        how = " (slipped out of the pinch)" if self._report(forces, states) else ""
        pads = f" (pad normal forces {forces} N)" if forces else ""
        return self.fail(f"hold lost at {', '.join(lost)}{how}, {self.lost_since - self.held_since:.1f} s into the "
                         f"watch{pads}")

    def _report(self, forces: list[float], states: list) -> bool:
        slipped = any(st.slipped for st in states)
        self.write("normal_forces_n", forces)
        self.write("slipped", slipped)
        return slipped
