"""``search_line_from_view``: Algorithm 1's range (x_left, x_right) from an RGB-D frame of the garment."""

from .behaviour import SearchLineFromView

__all__ = ["SearchLineFromView"]
