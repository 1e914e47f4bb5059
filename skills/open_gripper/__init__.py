"""``open_gripper``: open to full (or a given) width."""

from .behaviour import OpenGripper

__all__ = ["OpenGripper"]
