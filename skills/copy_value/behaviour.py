from py_trees.common import Status

from vtbt.bt.ports import Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill


@register_skill("copy_value")
class CopyValue(Skill):
    """Copy ``source`` to ``target``; SUCCESS. FAILURE if ``source`` has no value yet."""

    inputs = {"source": Port("any", "value to copy")}
    outputs = {"target": Port("any", "the copy")}

    def update(self) -> Status:
        if not self.has("source"):
            return self.fail("source has no value yet")
        self.write("target", self.read("source"))
        return Status.SUCCESS
