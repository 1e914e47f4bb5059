"""``move_joints``: a jerk-limited joint-space motion to a configuration (or the arm's home)."""

from .behaviour import MoveJoints

__all__ = ["MoveJoints"]
