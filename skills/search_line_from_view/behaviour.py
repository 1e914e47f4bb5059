"""Algorithm 1's search range from what the camera sees (the T-shirt paper, Sec. III-C: x_left and
x_right "can be easily extracted from visual information").

The range brackets the edge the camera sees at the search line's height, and the line is moved to
the edge's depth: a hanging shirt's drooped half is not in the hanger plane, and how far in front
of or behind it the edge hangs differs shirt by shirt (measured on the hanging station after the
move to the ready pose: the medium's side seam 4-6 cm in front, stiff large's 6 cm behind, soft
small's and soft large's leftmost cloth, their back, near the plane). Fingers closing across the
plane at a fixed depth pinch the edge only where it hangs between them; elsewhere they push it
aside and the search ends centimetres further in, on another part of the shirt (stiff large, its
seam 9 cm behind the line: the back, 8 cm further in). An edge nearer than ``keep_within_m``
is left to the touch search on the nominal line (the medium's seam, 1.5-3 cm off it, is pinched
there). The garment is told from the rest of the view by where it is (a box the hanger's known
pose gives), not by its colour.
"""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill
from vtbt.perception.edge_profile import Box, edge_point, frame_points


@register_skill("search_line_from_view")
class SearchLineFromView(Skill):
    """SUCCESS with ``x_left`` (``left_m`` outside the seen edge), ``x_right`` (``right_m`` inside
    it) and ``edge``, all at the height of ``line`` and the edge's depth (an edge within
    ``keep_within_m`` of the line's depth: ``edge`` only); FAILURE when the frame
    has no depth, no garment is seen at that height, or the edge is more than ``max_shift_m`` in
    depth from ``line`` (the view is not of what the tree expects)."""

    params = {
        "box_lo": Param("vec3", doc="lower corner of the region that holds the garment and nothing else in view (world, m)"),
        "box_hi": Param("vec3", doc="its upper corner"),
        "band_m": Param("float", 0.01, "the points within this of the line's height are the edge's", range=(0.001, 0.1)),
        "near_m": Param("float", 0.01, "the edge's depth: the median of the points within this of its x", range=(0.001, 0.1)),
        "left_m": Param("float", 0.03, "x_left this far outside the seen edge (surely no garment)", range=(0.0, 0.5)),
        "right_m": Param("float", 0.05, "x_right this far inside it (surely garment)", range=(0.005, 0.5)),
        "max_shift_m": Param("float", 0.1, "the edge's depth this far at most from line's", range=(0.0, 1.0)),
        "keep_within_m": Param("float", 0.0, "an edge seen within this of the line's depth is left to the touch search "
                               "alone: x_left and x_right are not written (wired to the nominal range's keys, it is kept)", range=(0.0, 1.0)),
        "side": Param("int", -1, "which edge: -1 the one at least x, +1 at greatest x", choices=(-1, 1)),
    }
    inputs = {
        "frame": Port("any", "a CameraFrame with depth (look_at's frame)"),
        "line": Port("vec3", "a point of the nominal search line (world, m): its height is kept"),
    }
    outputs = {
        "x_left": Port("vec3", "Algorithm 1's x_left (world, m)"),
        "x_right": Port("vec3", "its x_right"),
        "edge": Port("vec3", "the edge as seen (world, m)"),
    }

    @classmethod
    def params_problems(cls, params: dict) -> list[tuple[str, str]]:
        try:
            Box(tuple(params["box_lo"]), tuple(params["box_hi"]))
        except ValueError as e:
            return [("box_hi", f"with box_lo: {e}")]
        return []

    def update(self) -> Status:
        frame, line = self.read("frame"), np.asarray(self.read("line"), float)
        if getattr(frame, "depth_m", None) is None:
            return self.fail("the frame has no depth: capture it with look_at's depth on")
        try:
            box = Box(tuple(self.p["box_lo"]), tuple(self.p["box_hi"]))
        except ValueError as e:
            return self.fail(str(e))
        e = edge_point(frame_points(frame, box), float(line[2]), self.p["band_m"], self.p["near_m"], self.p["side"])
        if e is None:
            return self.fail(f"no garment seen within {self.p['band_m'] * 100:g} cm of the search height {line[2]:.3f} m "
                             f"in the box {list(box.lo)} - {list(box.hi)}")
        if abs(e[1] - line[1]) > self.p["max_shift_m"]:
            return self.fail(f"the edge seen at x {e[0]:.3f} hangs at y {e[1]:+.3f} m, {abs(e[1] - line[1]) * 100:.1f} cm "
                             f"from the search line's {line[1]:+.3f} (max_shift_m {self.p['max_shift_m']:g})")
        s = self.p["side"]
        self.write("edge", e.tolist())
        if abs(e[1] - line[1]) <= self.p["keep_within_m"]:
            return Status.SUCCESS  # the fingers close round it where the line runs
        self.write("x_left", [float(e[0] + s * self.p["left_m"]), float(e[1]), float(line[2])])
        self.write("x_right", [float(e[0] - s * self.p["right_m"]), float(e[1]), float(line[2])])
        return Status.SUCCESS
