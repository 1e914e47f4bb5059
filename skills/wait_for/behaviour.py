from py_trees.common import Status

from vtbt.bt.expr import ExprEvalError
from vtbt.bt.ports import Param
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill


@register_skill("wait_for")
class WaitFor(Skill):
    """Wait until ``condition`` is true (checked every tick); FAILURE after ``timeout_s``.

    Unlike ``condition:`` (true now or FAILURE now), this keeps waiting: for a contact, a value
    another branch of a parallel sets, a settle. A key with no value yet counts as false.
    """

    params = {
        "condition": Param("expr", doc="e.g. \"{force_n} > 2 and not {slipping}\""),
        "timeout_s": Param("float", 10.0, "robot-clock seconds to wait at most", range=(0.0, None)),
    }

    def initialise(self) -> None:
        super().initialise()
        self.deadline = self.clock_s() + self.p["timeout_s"]

    def update(self) -> Status:
        cond = self.p["condition"]
        try:
            if cond.evaluate():
                return Status.SUCCESS
        except ExprEvalError:
            pass
        if self.clock_s() >= self.deadline:
            return self.fail(f"'{cond.source}' still false after {self.p['timeout_s']:g} s ({cond.values()})")
        return Status.RUNNING
