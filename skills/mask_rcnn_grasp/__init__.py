"""``mask_rcnn_grasp``: the dressing paper's garment grasp (Sec. IV-D, Fig. 5a-b).

Segment the hanging gown's collar and back-opening edges with a Mask R-CNN trained on the sim's
renders, grasp the collar near the hanging point with the first hand, then the edge next to it with
the second; back-projected with depth, confirmed by tactile contact.

Modules: ``collect`` (skill ``collect_dressing_seg`` + ``vtbt collect dressing-seg``), ``model``
(the network, data, training loop; torch is imported only there), ``train`` / ``evaluate``
(``vtbt train|eval mask-rcnn``), ``geometry`` (grasp points from masks), ``coco`` (RLE, AP50),
``behaviour`` (the skill).
"""

from . import collect  # noqa: F401 - registers the collector skill and `vtbt collect dressing-seg`
from . import evaluate, train  # noqa: F401,E402 - register `vtbt train|eval mask-rcnn` (torch imported lazily)
from .behaviour import MaskRcnnGrasp  # noqa: E402

__all__ = ["MaskRcnnGrasp"]
