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
    cloth (or closed on nothing) has pads that feel nothing."""

    params = {
        "pads": Param("list", ["left_left_pad", "left_right_pad", "right_left_pad", "right_right_pad"],
                      "tactile parts that must all feel contact"),
        "locks": Param("list", [], "cloth-lock parts that must also report a held cloth (simulation's grasp)"),
        "min_force_n": Param("float", 0.0, "each pad's normal force must also reach this", range=(0.0, None)),
        "hold_s": Param("float", 1.0, "contact must last this long", range=(0.0, None)),
        "timeout_s": Param("float", 3.0, "FAILURE if not established by then", range=(0.0, None)),
    }
    outputs = {"normal_forces_n": Port("list", "each pad's normal force at the end, N")}

    def setup(self, **kwargs) -> None:
        robot = robot_of(self)
        self.sensors = [robot.part(n, TactileSensor) for n in self.p["pads"]]
        self.locks = [robot.part(n, ClothLock) for n in self.p["locks"]]

    def initialise(self) -> None:
        super().initialise()
        self.t0 = self.clock_s()
        self.since = None

    def update(self) -> Status:
        frames = [s.read() for s in self.sensors]
        now = self.clock_s()
        forces = [round(float(f.normal_force_n), 3) for f in frames]
        pads_ok = all(f.contact and f.normal_force_n >= self.p["min_force_n"] for f in frames)
        if pads_ok and all(lk.state().locked for lk in self.locks):
            self.since = now if self.since is None else self.since
            if now - self.since + 1e-9 >= self.p["hold_s"]:
                self.write("normal_forces_n", forces)
                return Status.SUCCESS
        else:
            self.since = None
            if now - self.t0 > self.p["timeout_s"]:
                self.write("normal_forces_n", forces)
                lost = [n for n, f in zip(self.p["pads"], frames) if not f.contact or f.normal_force_n < self.p["min_force_n"]]
                lost += [n for n, lk in zip(self.p["locks"], self.locks) if not lk.state().locked]
                return self.fail(f"not held at {', '.join(lost)} (pad normal forces {forces} N)")
        return Status.RUNNING
