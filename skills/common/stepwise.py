"""Skills written as a generator of steps: the algorithm reads top to bottom (move, close, read
the pad, decide), and yields wherever the robot has to move or settle; ``update`` resumes it."""

from __future__ import annotations

from typing import Iterator

from py_trees.common import Status

from vtbt.bt.skill import Skill
from vtbt.errors import VtbtError
from vtbt.robot.messages import MotionStatus


class StepwiseSkill(Skill):
    """Subclasses write ``steps()``; they use ``yield from self.wait(status)`` for a motion and
    ``yield from self.settle(seconds)`` for a pause. A ``VtbtError`` raised in ``steps`` fails the
    skill with its message; the ``timeout_s`` param bounds the whole skill."""

    def steps(self) -> Iterator[None]:
        raise NotImplementedError

    def finished(self, ok: bool) -> None:
        """Write outputs (after SUCCESS, and after FAILURE or a halt for what was measured so far)."""

    def stop_motion(self, reason: str) -> None:
        """Stop whatever this skill moves (timeout, halt)."""

    def watch(self) -> None:
        """Called on every tick while a motion or a pause runs: a limit that must hold between the
        steps' own readings (the shear through a 1 cm step can rise by 7 px). Raise ``VtbtError``,
        having stopped what moves, to fail the skill there."""

    def wait(self, st: MotionStatus) -> Iterator[None]:
        self._waiting = st
        yield
        if st.state == "aborted":
            raise VtbtError(f"motion aborted: {st.reason}")

    def settle(self, seconds: float) -> Iterator[None]:
        self._until = self.clock_s() + seconds
        yield

    def initialise(self) -> None:
        super().initialise()
        self._deadline = self.clock_s() + self.p["timeout_s"]
        self.timed_out = False  # set before finished(False) when timeout_s ran out
        self._waiting: MotionStatus | None = None
        self._until = -1.0
        self._steps = self.steps()

    def update(self) -> Status:
        if self.clock_s() > self._deadline:
            self.stop_motion(f"{self.skill_name} timed out")
            self.timed_out = True
            self.finished(False)
            return self.fail(f"timed out after {self.p['timeout_s']:g} s")
        if (self._waiting is not None and not self._waiting.done) or self.clock_s() < self._until:
            try:
                self.watch()
            except VtbtError as e:
                self.finished(False)
                return self.fail(str(e))
            return Status.RUNNING
        self._waiting = None
        try:
            next(self._steps)
        except StopIteration:
            self.finished(True)
            return Status.SUCCESS
        except VtbtError as e:
            self.finished(False)
            return self.fail(str(e))
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if new_status is Status.INVALID and self._waiting is not None and not self._waiting.done:
            self.stop_motion("halted by the tree")
        if new_status is Status.INVALID and self.status is Status.RUNNING:
            self.finished(False)  # halted (a guard beside it failed): keep what was measured so far
