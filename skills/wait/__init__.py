"""``wait``: RUNNING until a duration of robot-clock time has passed, then SUCCESS."""

from .behaviour import Wait

__all__ = ["Wait"]
