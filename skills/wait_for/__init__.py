"""``wait_for``: RUNNING until a condition over the blackboard holds; FAILURE at the timeout."""

from .behaviour import WaitFor

__all__ = ["WaitFor"]
