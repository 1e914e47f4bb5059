from py_trees.common import Status

from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill


@register_skill("log")
class Log(Skill):
    """Write ``message`` (and the ``value`` input, when wired) to the event log; SUCCESS.

    Marks moments of a run for the timeline (``vtbt log``): "grasp confirmed", "retrying".
    """

    params = {
        "message": Param("str", doc="text for the timeline"),
        "level": Param("str", "info", "severity shown in the timeline", choices=("info", "warn", "error")),
    }
    inputs = {"value": Port("any", "a blackboard value to show with the message", default=None)}

    def update(self) -> Status:
        rec = {"event": "log", "sim_s": round(self.clock_s(), 6), "node": self._vt_path,
               "level": self.p["level"], "message": self.p["message"]}
        if self.has("value"):
            rec["value"] = self.read("value")
        self.ctx.log(rec)
        return Status.SUCCESS
