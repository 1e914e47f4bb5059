"""``force_tracking_enclose``: T-shirt paper Algorithm 2 (tactile field, Eq. 3 affine fit, Eq. 4 shift).

This slice ships the numerical core (``model.py``); the skill that drives the arm through the
enclosing motion comes with the T-shirt scene.
"""

from . import train  # noqa: E402,F401 - registers `vtbt train tactile-field`
