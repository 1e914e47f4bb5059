"""``collar_margin``: the T-shirt paper's safety margin, measured on the scene's ground truth."""

from .behaviour import CollarMargin

__all__ = ["CollarMargin"]
