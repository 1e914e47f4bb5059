"""``tactile_edge``: contact, SSIM and the pose of a cloth edge in a tactile pad."""

from .behaviour import TactileEdge

__all__ = ["TactileEdge"]
