"""``verify_hanging``: whether the shirt hangs on both hanger arms, from the scene's ground truth."""

from .behaviour import VerifyHanging

__all__ = ["VerifyHanging"]
