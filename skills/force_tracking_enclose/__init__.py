"""``force_tracking_enclose``: T-shirt paper Algorithm 2 (tactile field, Eq. 3 affine fit, Eq. 4 shift)
and its two baselines (fixed-position, local force-gradient), driving the arm through the
enclosing motion."""

from . import bench, collect, train  # noqa: F401 - register `vtbt collect tshirt-*`, `vtbt train tactile-field`, `vtbt bench hanging`
from .behaviour import ForceTrackingEnclose
from .scan import TactileFieldScan

__all__ = ["ForceTrackingEnclose", "TactileFieldScan"]
