"""``log``: write a message (and optionally a blackboard value) into the run's event log."""

from .behaviour import Log

__all__ = ["Log"]
