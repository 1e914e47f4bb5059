"""Demonstration files: a taught path resampled at 1 cm, recorded demonstrations, and bad files
reported by name."""

from __future__ import annotations

import numpy as np
import pytest

from skills.force_tracking_enclose.demo import anchored, demo_grasp, load_demo, resample
from vtbt.errors import VtbtError


def test_resample_keeps_the_ends_and_spaces_points_1cm():
    P = resample(np.array([[0.0, 0.0], [-0.1, 0.0], [-0.1, 0.05]]), 0.01)
    assert np.allclose(P[0], [0, 0]) and np.allclose(P[-1], [-0.1, 0.05])
    steps = np.linalg.norm(np.diff(P, axis=0), axis=1)
    assert np.all(steps <= 0.01 + 1e-9) and len(P) == 16  # 15 cm of path: 15 steps, each <= 1 cm of arc
    assert np.median(steps) > 0.009


def test_shipped_path_loads(tmp_path):
    X, F = load_demo("robots/tshirt_hanging/demo_path.yaml")
    assert X.shape[1] == 2 and len(X) > 20 and np.all(F == 0)
    # the search leaves the grasp about 7 cm right of the free hanger tip; the path reaches past it
    # and rises above the hanger (0.19 m over the search line)
    assert X[:, 0].min() < -0.1 and X[:, 1].max() > 0.19


def test_recorded_demo_round_trips_and_bad_files_are_named(tmp_path):
    X = np.cumsum(np.full((10, 2), 0.01), axis=0)
    np.savez(tmp_path / "d.npz", X_d=X, F_d=X * 10)
    Xd, Fd = load_demo(str(tmp_path / "d.npz"))
    assert np.allclose(Xd, X) and np.allclose(Fd, X * 10)
    np.savez(tmp_path / "bad.npz", X_d=X)
    with pytest.raises(VtbtError, match="bad.npz.*X_d, F_d"):
        load_demo(str(tmp_path / "bad.npz"))
    (tmp_path / "p.yaml").write_text("waypoints_m: [[0, 0]]\n")
    with pytest.raises(VtbtError, match="p.yaml.*at least two"):
        load_demo(str(tmp_path / "p.yaml"))
    with pytest.raises(VtbtError, match="file not found"):
        load_demo(str(tmp_path / "missing.npz"))


def test_tree_without_a_demo_is_rejected_at_load(tmp_path):
    from vtbt.bt.loader import validate_files

    (tmp_path / "t.yaml").write_text("root:\n  skill: force_tracking_enclose\n  params: {method: fixed}\n")
    diags = validate_files([str(tmp_path / "t.yaml")])
    assert any("demo" in str(d) for d in diags), diags


def test_anchored_makes_up_the_gap_to_the_demonstrations_path_over_its_first_stretch(tmp_path):
    X = resample(np.array([[0.0, 0.0], [-0.2, 0.0], [-0.2, 0.1]]), 0.01)
    gap = np.array([-0.04, 0.01])
    Y = anchored(X, gap, 0.1)
    assert np.allclose(Y[0], X[0]) and np.allclose(Y[10:], X[10:] + gap)  # 10 cm in: beside it by the gap
    assert np.allclose(Y[5], X[5] + gap / 2)  # linearly in path length
    assert np.allclose(anchored(X, gap, 0.0), X + gap)
    assert np.allclose(demo_grasp("skills/force_tracking_enclose/data/demo_medium.npz"), [0.695, 0.41])  # recorded
    (tmp_path / "p.yaml").write_text("waypoints_m: [[0, 0], [0.1, 0]]\nx_grasp: [0.7, 0.46]\n")
    with pytest.raises(VtbtError, match=r"p.yaml: x_grasp must be \[x, y, z\]"):
        demo_grasp(str(tmp_path / "p.yaml"))
    (tmp_path / "q.yaml").write_text("waypoints_m: [[0, 0], [0.1, 0]]\n")
    assert demo_grasp(str(tmp_path / "q.yaml")) is None
