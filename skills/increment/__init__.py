"""``increment``: add to an integer counter (attempt counts, loop indices)."""

from .behaviour import Increment

__all__ = ["Increment"]
