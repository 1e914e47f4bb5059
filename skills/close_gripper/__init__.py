"""``close_gripper``: grasp with a force, and confirm something is held."""

from .behaviour import CloseGripper

__all__ = ["CloseGripper"]
