"""``release_latch``: switch off a scene's attachments (rail hooks holding a gown)."""

from .behaviour import ReleaseLatch

__all__ = ["ReleaseLatch"]
