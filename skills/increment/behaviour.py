from py_trees.common import Status

from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill


@register_skill("increment")
class Increment(Skill):
    """``result = value + by``; SUCCESS. Wire both ports to one key to count in place.

    FAILURE when ``limit`` is set and the result would exceed it (a bounded retry counter).
    """

    params = {
        "by": Param("int", 1, "step"),
        "limit": Param("int", -1, "largest allowed result; -1 = unbounded"),
    }
    inputs = {"value": Port("int", "counter to add to")}
    outputs = {"result": Port("int", "value + by")}

    def update(self) -> Status:
        result = self.read("value") + self.p["by"]
        limit = self.p["limit"]
        if limit >= 0 and result > limit:
            return self.fail(f"counter would reach {result}, above the limit {limit}")
        self.write("result", result)
        return Status.SUCCESS
