"""search_line_from_view: Algorithm 1's range from the front camera, on the simulated hanging stations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

STATIONS = Path(__file__).resolve().parents[1] / "robots" / "tshirt_hanging"
READY = {"skill": "move_to_pose", "inputs": {"position": [0.46, -0.03, 0.46], "rpy_deg": [0.0, 90.0, 0.0]}}
LOOK = {"skill": "look_at", "params": {"camera": "front"}, "outputs": {"frame": "{view}"}}
BOX = {"box_lo": [0.52, -0.14, 0.25], "box_hi": [1.0, 0.10, 0.62]}  # the tree's: below the hanger, right of the fingers


def _range(line, **params):
    return {"skill": "search_line_from_view", "params": {**BOX, **params},
            "inputs": {"frame": "{view}", "line": line},
            "outputs": {"x_left": "{x_left}", "x_right": "{x_right}", "edge": "{edge}"}}


def _cloth(backend) -> np.ndarray:
    from vtbt.robot.interfaces import SceneTruth

    return backend.robot.part("truth", SceneTruth).read().vertices["shirt"]


def _leftmost_at(backend, z: float) -> np.ndarray:
    """The cloth's own leftmost point at height ``z``: where its mesh edges cross that height (the
    mesh is 3 cm coarse, and a seam that slants in depth puts its nearest vertex 1-2 cm off)."""
    from vtbt.robot.interfaces import SceneTruth

    t = backend.robot.part("truth", SceneTruth).read()
    P, faces = t.vertices["shirt"], np.asarray(t.labels["faces"])
    edges = np.unique(np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1), axis=0)
    a, b = P[edges[:, 0]], P[edges[:, 1]]
    crosses = (a[:, 2] - z) * (b[:, 2] - z) <= 0
    a, b = a[crosses], b[crosses]
    s = (z - a[:, 2]) / np.where(b[:, 2] != a[:, 2], b[:, 2] - a[:, 2], 1.0)
    points = a + s[:, None] * (b - a)
    return points[np.argmin(points[:, 0])]


@pytest.mark.parametrize("station", ["setup.yaml", "stiff_large.yaml"])
def test_the_range_brackets_the_edge_where_it_hangs(vtbt_harness, station):
    """The medium's side seam hangs in front of the hanger plane, stiff large's behind it: the
    range is at the edge's depth, bracketing the leftmost cloth at the line's height."""
    from vtbt.backends.mujoco.backend import MujocoBackend

    b = MujocoBackend(robot=str(STATIONS / station))
    line = [0.58, -0.03, 0.41]
    res = vtbt_harness.run_tree({"tree": "see", "root": {"sequence": [READY, LOOK, _range(line)]}},
                                backend=b, max_time_s=20.0)
    assert res.status == "SUCCESS", res.reason
    P = _cloth(b)
    edge = _leftmost_at(b, 0.41)
    seen = np.asarray(res.outputs["edge"])
    # x within 1 cm; depth within 2 cm, well inside the 7 cm the fingers open either side of the line
    # (on its settled start state the camera puts stiff large's seam 1.5 cm off its crossing in depth)
    assert abs(seen[0] - edge[0]) < 0.01 and abs(seen[1] - edge[1]) < 0.02, (seen, edge)
    assert abs(seen[1] - line[1]) > 0.02  # neither edge hangs where the nominal line runs
    left, right = np.asarray(res.outputs["x_left"]), np.asarray(res.outputs["x_right"])
    assert left[0] == pytest.approx(seen[0] - 0.03) and right[0] == pytest.approx(seen[0] + 0.05)
    assert left[1] == right[1] == seen[1] and left[2] == right[2] == 0.41
    assert not np.any((np.abs(P[:, 2] - 0.41) < 0.01) & (np.abs(P[:, 1] - seen[1]) < 0.03) & (P[:, 0] < left[0]))


def test_no_garment_at_the_height_or_too_far_off_the_line_fails_and_says_why(vtbt_harness):
    station = str(STATIONS / "setup.yaml")
    high = vtbt_harness.run_tree({"tree": "see", "root": {"sequence": [READY, LOOK, _range([0.58, -0.03, 0.80])]}},
                                 robot=station, max_time_s=20.0)
    assert high.status == "FAILURE" and "no garment seen" in high.reason and "0.800" in high.reason, high.reason
    assert "x_left" not in high.outputs
    far = vtbt_harness.run_tree({"tree": "see", "root": {"sequence": [READY, LOOK,
                                                                      _range([0.58, 0.10, 0.41], max_shift_m=0.05)]}},
                                robot=station, max_time_s=20.0)
    assert far.status == "FAILURE" and "max_shift_m" in far.reason, far.reason


def test_an_edge_near_the_line_is_left_to_the_touch_search(vtbt_harness):
    """Within keep_within_m of the line's depth the range is not written: wired to the nominal
    range's own keys (as the hanging tree wires it), the nominal range stays."""
    nominal = {"x_left": [0.58, -0.03, 0.41], "x_right": [0.74, -0.03, 0.41]}
    res = vtbt_harness.run_tree({"tree": "see", "root": {"sequence": [READY, LOOK, _range("{x_left}", keep_within_m=0.1)]}},
                                robot=str(STATIONS / "setup.yaml"), blackboard=nominal, max_time_s=20.0)
    assert res.status == "SUCCESS", res.reason
    assert res.outputs["x_left"] == nominal["x_left"] and res.outputs["x_right"] == nominal["x_right"]
    assert res.outputs["edge"][1] != -0.03 and res.outputs["edge"][2] == 0.41
