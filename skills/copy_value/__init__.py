"""``copy_value``: copy one blackboard value to another key (e.g. keep the last good grasp)."""

from .behaviour import CopyValue

__all__ = ["CopyValue"]
