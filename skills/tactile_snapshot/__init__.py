"""``tactile_snapshot``: keep the current tactile image (e.g. the empty pad, as a reference)."""

from .behaviour import TactileSnapshot

__all__ = ["TactileSnapshot"]
