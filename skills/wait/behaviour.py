from py_trees.common import Status

from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill


@register_skill("wait")
class Wait(Skill):
    """Wait ``duration_s`` of robot-clock time (simulated in MuJoCo, wall on hardware).

    SUCCESS once the time has passed; never FAILURE. The duration is a param, or the optional
    ``duration_s`` input when wired (e.g. a settling time computed by an earlier skill).
    """

    params = {"duration_s": Param("float", 1.0, "seconds to wait", range=(0.0, None))}
    inputs = {"duration_s": Port("float", "overrides the param when wired", default=None)}
    outputs = {"waited_s": Port("float", "robot-clock seconds actually waited")}

    def initialise(self) -> None:
        super().initialise()
        wired = self.read("duration_s")
        self._duration = float(self.p["duration_s"] if wired is None else wired)
        self._start = self.clock_s()

    def update(self) -> Status:
        waited = self.clock_s() - self._start
        if waited + 1e-9 < self._duration:
            return Status.RUNNING
        self.write("waited_s", waited)
        return Status.SUCCESS
