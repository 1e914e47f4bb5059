"""``arm_covered``: whether the front camera sees the free hanger arm behind the shirt."""

from .behaviour import ArmCovered

__all__ = ["ArmCovered"]
