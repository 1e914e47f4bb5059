"""``move_to_pose``: put the tool at a pose, through IK and a joint motion or along a straight line."""

from .behaviour import MoveToPose

__all__ = ["MoveToPose"]
