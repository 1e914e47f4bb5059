"""COCO-style masks and the metrics ``vtbt eval mask-rcnn`` reports, written here (no pycocotools).

- Masks are stored as COCO *uncompressed* RLE: ``{"size": [h, w], "counts": [n0, n1, ...]}``,
  run lengths over the column-major (Fortran-order) flattened mask, starting with a run of zeros.
- :func:`ap50` is the VOC/COCO-style average precision at mask IoU >= 0.5 for one category:
  detections sorted by score over all images, greedy matching to unmatched ground truths,
  precision made monotone, integrated with COCO's 101 recall points.
"""

from __future__ import annotations

from typing import Any

import numpy as np

CATEGORIES = [{"id": 1, "name": "collar"}, {"id": 2, "name": "edge"}]


def rle_encode(mask: np.ndarray) -> dict[str, Any]:
    m = np.asarray(mask, bool)
    flat = m.flatten(order="F")
    change = np.flatnonzero(flat[1:] != flat[:-1]) + 1
    runs = np.diff(np.r_[0, change, flat.size]).tolist()
    counts = ([0] + runs) if flat.size and flat[0] else runs
    return {"size": [int(m.shape[0]), int(m.shape[1])], "counts": [int(c) for c in counts]}


def rle_decode(rle: dict[str, Any]) -> np.ndarray:
    h, w = rle["size"]
    counts = np.asarray(rle["counts"], np.int64)
    if counts.sum() != h * w:
        raise ValueError(f"RLE counts sum to {counts.sum()}, not {h} x {w}")
    vals = np.arange(len(counts)) % 2
    return np.repeat(vals, counts).astype(bool).reshape((h, w), order="F")


def bbox(mask: np.ndarray) -> list[float]:
    """COCO [x, y, width, height] of a mask's pixels."""
    ys, xs = np.nonzero(mask)
    if not len(xs):
        return [0.0, 0.0, 0.0, 0.0]
    return [float(xs.min()), float(ys.min()), float(xs.max() - xs.min() + 1), float(ys.max() - ys.min() + 1)]


def mask_iou(a: np.ndarray, b: np.ndarray) -> float:
    inter = np.logical_and(a, b).sum()
    union = np.logical_or(a, b).sum()
    return float(inter / union) if union else 0.0


def ap50(dets: list[tuple[int, float, np.ndarray]], gts: dict[int, list[np.ndarray]], iou_thr: float = 0.5) -> float:
    """Average precision at IoU >= ``iou_thr`` of one category.

    Args:
        dets: (image id, score, H x W bool mask) for every detection of the category.
        gts: image id -> ground-truth masks of the category (images without any may be absent).
    Returns: AP in [0, 1]; NaN when there is no ground truth at all.
    """
    n_gt = sum(len(v) for v in gts.values())
    if n_gt == 0:
        return float("nan")
    order = sorted(range(len(dets)), key=lambda i: -dets[i][1])
    used = {k: np.zeros(len(v), bool) for k, v in gts.items()}
    tp = np.zeros(len(order))
    for rank, i in enumerate(order):
        img, _, m = dets[i]
        best, best_j = iou_thr, -1
        for j, g in enumerate(gts.get(img, [])):
            if used[img][j]:
                continue
            iou = mask_iou(m, g)
            if iou >= best:
                best, best_j = iou, j
        if best_j >= 0:
            used[img][best_j] = True
            tp[rank] = 1
    if not len(tp):
        return 0.0
    ctp = np.cumsum(tp)
    recall = ctp / n_gt
    precision = ctp / np.arange(1, len(tp) + 1)
    for k in range(len(precision) - 2, -1, -1):  # monotone precision envelope
        precision[k] = max(precision[k], precision[k + 1])
    ap = 0.0
    for r in np.linspace(0, 1, 101):
        idx = np.searchsorted(recall, r, side="left")
        ap += precision[idx] if idx < len(precision) else 0.0
    return ap / 101
