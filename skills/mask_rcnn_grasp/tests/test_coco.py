"""RLE and AP50 (numbers in, numbers out)."""

import numpy as np
import pytest

from skills.mask_rcnn_grasp import coco
from skills.mask_rcnn_grasp.geometry import collar_grasp_point, edge_grasp_point
from vtbt.perception.pinhole import backproject, project


@pytest.mark.parametrize("seed", range(5))
def test_rle_round_trip(seed):
    rng = np.random.default_rng(seed)
    m = rng.random((24, 31)) < rng.uniform(0.05, 0.95)
    if seed == 0:
        m[:] = False
    if seed == 1:
        m[:] = True
    r = coco.rle_encode(m)
    assert sum(r["counts"]) == m.size and r["size"] == [24, 31]
    assert np.array_equal(coco.rle_decode(r), m)


def test_rle_is_column_major_starting_with_zeros():
    m = np.zeros((2, 3), bool)
    m[0, 0] = True  # first pixel of the column-major order is on: a zero-length run of zeros first
    m[1, 2] = True
    assert coco.rle_encode(m)["counts"] == [0, 1, 4, 1]


def test_ap50():
    a = np.zeros((10, 10), bool)
    a[2:6, 2:6] = True
    b = np.zeros((10, 10), bool)
    b[6:9, 6:9] = True
    gts = {0: [a], 1: [b]}
    assert coco.ap50([(0, 0.9, a), (1, 0.8, b)], gts) == pytest.approx(1.0)
    # a confident false positive first: precision 1/2 at recall .5 and 2/3 at recall 1
    ap = coco.ap50([(0, 0.99, b), (0, 0.9, a), (1, 0.8, b)], gts)
    assert ap == pytest.approx(2 / 3, abs=0.01)
    # a detection that overlaps less than half does not count; a duplicate is a false positive
    shifted = np.roll(a, 3, axis=1)
    assert coco.mask_iou(shifted, a) < 0.5
    assert coco.ap50([(0, 0.9, shifted)], {0: [a]}) == 0.0
    assert coco.ap50([(0, 0.9, a), (0, 0.8, a)], {0: [a]}) == pytest.approx(1.0)  # recall 1 reached first
    assert coco.ap50([], gts) == 0.0
    assert np.isnan(coco.ap50([(0, 0.5, a)], {}))


def test_backproject_inverts_project_and_grasp_rules():
    K = np.array([[300.0, 0, 160], [0, 300.0, 120], [0, 0, 1]])
    X_WC = np.eye(4)
    X_WC[:3, :3] = np.array([[0, -1, 0], [0, 0, -1], [1, 0, 0]]).T  # looking along world +x
    X_WC[:3, 3] = [0.0, 0.0, 1.0]
    # a collar band: a horizontal stretch at z = 1.1 from y = -0.1 .. 0.1, then drooping for y > 0.1
    ys = np.linspace(-0.1, 0.3, 400)
    zs = np.where(ys <= 0.1, 1.1, 1.1 - 0.8 * (ys - 0.1))
    P = np.stack([np.full_like(ys, 1.0), ys, zs], 1)
    uv, z = project(P, K, X_WC)
    mask = np.zeros((240, 320), bool)
    depth = np.zeros((240, 320), np.float32)
    for (u, v), d in zip(uv, z):
        mask[int(round(v)), int(round(u))] = True
        depth[int(round(v)), int(round(u))] = d
    Q = backproject(mask, depth, K, X_WC)
    assert np.abs(Q[:, 0] - 1.0).max() < 1e-6  # the plane x = 1 comes back
    edge = np.stack([np.full(50, 1.0), np.full(50, -0.12), np.linspace(1.1, 0.6, 50)], 1)  # under the end clip
    free = np.stack([np.full(50, 1.0), np.full(50, 0.32), np.linspace(0.9, 0.4, 50)], 1)  # the drooping end's
    g = collar_grasp_point(Q, [free, edge])
    # 6.5 cm in from the clipped end (y = -0.1), 1.75 cm under the top edge
    assert abs(g[1] - (-0.1 + 0.065)) < 0.01 and abs(g[2] - (1.1 - 0.0175)) < 1e-6
    # if instead the edge at the stretch's other end reached highest, that end would be the clipped one
    g_other = collar_grasp_point(Q, [edge - [0, 0, 0.2], edge + [0, 0.26, 0]])
    assert abs(g_other[1] - (0.125 - 0.065)) < 0.015
    e = edge_grasp_point([free, edge], g, drop_m=0.07)
    assert abs(e[1] + 0.12) < 1e-9 and g[2] - 0.12 <= e[2] <= g[2] - 0.07


def test_edge_pose_straddles_a_twisted_cloth():
    from skills.mask_rcnn_grasp.behaviour import collar_pose, edge_pose
    from skills.mask_rcnn_grasp.geometry import local_normal

    rng = np.random.default_rng(0)
    th = np.radians(30)  # cloth plane turned 30 deg about z from the y-z plane
    n_true = np.array([np.cos(th), np.sin(th), 0.0])
    t = np.array([-np.sin(th), np.cos(th), 0.0])
    P = np.array([0.4, 0.0, 1.0]) + rng.uniform(-0.04, 0.04, (300, 1)) * t + rng.uniform(-0.04, 0.04, (300, 1)) * [0, 0, 1]
    n = local_normal(P, np.array([0.4, 0.0, 1.0]))
    assert abs(abs(n @ n_true) - 1) < 1e-6 and n[0] > 0
    X = edge_pose(np.zeros(3), np.array([-n[1], n[0], 0.0]), n)
    R = X[:3, :3]
    assert np.allclose(R.T @ R, np.eye(3)) and np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(R[:, 1], n) and abs(R[:, 2] @ n) < 1e-9  # fingers across the cloth, approach along it
    X1 = collar_pose(np.zeros(3), -1.0, 30.0)
    assert np.allclose(X1[:3, 1], [1, 0, 0]) and np.isclose(np.linalg.det(X1[:3, :3]), 1.0)
    assert X1[2, 2] < -0.8 and X1[1, 2] < 0  # down, tilted toward -y
