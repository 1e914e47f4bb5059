"""``cloth_held``: check by touch that grippers hold cloth."""

from .behaviour import ClothHeld

__all__ = ["ClothHeld"]
