from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.robot.interfaces import Latch


@register_skill("release_latch")
class ReleaseLatch(PartSkill):
    """Release every attachment of ``latch`` (e.g. take the gown's clips off the rail).

    SUCCESS once the latch reports all of them released; FAILURE if one stays engaged."""

    part_param = "latch"
    part_kind = Latch
    params = {"latch": Param("str", "rail", "latch part")}
    outputs = {"released": Port("int", "how many attachments were engaged and are now released")}

    def update(self) -> Status:
        before = sum(self.part.state().engaged)
        self.part.release()
        st = self.part.state()
        if any(st.engaged):
            return self.fail(f"still engaged: {[n for n, e in zip(st.names, st.engaged) if e]}")
        self.write("released", int(before))
        return Status.SUCCESS
