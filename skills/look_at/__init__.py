"""``look_at``: capture an RGB-D frame from a camera into the blackboard."""

from .behaviour import LookAt

__all__ = ["LookAt"]
