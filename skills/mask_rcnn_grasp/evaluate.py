"""``vtbt eval mask-rcnn --data DIR --weights W.pt``: mask AP50, grasp-point error, inference time.

On held-out renders (a ``vtbt collect dressing-seg`` folder made with another seed):

- **AP50** per class (collar, edge): masks thresholded at p > 0.5, IoU >= 0.5, COCO 101-point AP
  over all images (``coco.ap50``, written here: pycocotools is not installed).
- **grasp-point error**: the first hand's grasp point chosen from the highest-scoring predicted
  collar mask and the edge masks scoring >= 0.5 (``geometry.collar_grasp_point``, the skill's
  rule) back-projected with the render's depth, against the ground truth (``collect.gt_collar_grasp``:
  on the collar's top two rows, 2 columns = 7 cm of cloth in from the end clip, from the simulator); median and 90th percentile in cm. An image with no collar
  detection counts as a miss (reported, and excluded from the median).
- **inference time** per image: the network's forward pass on one 240 x 320 image, 2 threads.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from typing import Any

import numpy as np

from vtbt.commands import register_command
from vtbt.errors import VtbtError
from vtbt.perception.pinhole import backproject

from . import coco
from .geometry import collar_grasp_point

TARGETS = {"collar_ap50": 0.8, "median_grasp_error_cm": 2.0, "s_per_image": 0.3}


def evaluate(model: Any, data: Any, progress: bool = False) -> dict[str, Any]:
    from .model import timed_predict

    dets: dict[int, list] = {1: [], 2: []}
    gts: dict[int, dict[int, list]] = {1: {}, 2: {}}
    errors, misses, no_point, times = [], 0, 0, []
    it = range(len(data))
    if progress:
        from tqdm import tqdm

        it = tqdm(it, desc="eval", unit="img")
    timed_predict(model, data.rgb[0])  # warm-up: first call allocates
    for i in it:
        labels, masks = data.masks(i)
        for c in (1, 2):
            gts[c][i] = [m for lab, m in zip(labels, masks) if lab == c]
        pred, dt = timed_predict(model, data.rgb[i], score_thresh=0.05)
        times.append(dt)
        for lab, s, m in zip(pred["labels"], pred["scores"], pred["masks"]):
            if int(lab) in dets:
                dets[int(lab)].append((i, float(s), m))
        collar = [(s, m) for lab, s, m in zip(pred["labels"], pred["scores"], pred["masks"]) if lab == 1]
        ex = data.images[i]["extras"]
        if not collar:
            misses += 1
            continue
        _, m = max(collar, key=lambda t: t[0])
        K, X_WC, depth = np.array(ex["K"]), np.array(ex["X_WC"]), data.depth(i)
        edges = [backproject(em, depth, K, X_WC) for lab, s, em in zip(pred["labels"], pred["scores"], pred["masks"])
                 if lab == 2 and s >= 0.5]
        g = collar_grasp_point(backproject(m, depth, K, X_WC), edges)
        if g is None:
            no_point += 1
            continue
        errors.append(float(np.linalg.norm(g - np.array(ex["collar_grasp_W"]))))
    err_cm = np.array(errors) * 100
    out = {
        "images": len(data),
        "collar_ap50": round(coco.ap50(dets[1], gts[1]), 4),
        "edge_ap50": round(coco.ap50(dets[2], gts[2]), 4),
        "median_grasp_error_cm": round(float(np.median(err_cm)), 3) if len(err_cm) else None,
        "p90_grasp_error_cm": round(float(np.percentile(err_cm, 90)), 3) if len(err_cm) else None,
        "no_collar_detected": misses,
        "no_grasp_point": no_point,
        "s_per_image": round(float(np.mean(times)), 4),
        "s_per_image_median": round(float(np.median(times)), 4),
    }
    return out


def report(m: dict[str, Any]) -> str:
    ok = {
        "collar_ap50": m["collar_ap50"] >= TARGETS["collar_ap50"],
        "median_grasp_error_cm": m["median_grasp_error_cm"] is not None
        and m["median_grasp_error_cm"] <= TARGETS["median_grasp_error_cm"],
        "s_per_image": m["s_per_image"] <= TARGETS["s_per_image"],
    }
    mark = {True: "meets", False: "MISSES"}
    return "\n".join([
        f"{m['images']} held-out renders",
        f"collar mask AP50   {m['collar_ap50']:.3f}   (target >= 0.8: {mark[ok['collar_ap50']]})",
        f"edge mask AP50     {m['edge_ap50']:.3f}",
        f"grasp-point error  median {m['median_grasp_error_cm']} cm, p90 {m['p90_grasp_error_cm']} cm, "
        f"no collar detected in {m['no_collar_detected']}, no grasp point from the masks in {m['no_grasp_point']} "
        f"(target median <= 2 cm: {mark[ok['median_grasp_error_cm']]})",
        f"inference          {m['s_per_image']:.3f} s/image mean, {m['s_per_image_median']:.3f} median "
        f"(target <= 0.3 s: {mark[ok['s_per_image']]})",
    ])


@register_command("eval", "mask-rcnn", "collar/edge mask AP50, grasp-point error (cm), inference time on held-out renders")
def eval_main(argv: list[str]) -> int:
    from .model import Dataset, load_model

    ap = argparse.ArgumentParser(prog="vtbt eval mask-rcnn", description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", required=True, help="held-out dataset folder (vtbt collect dressing-seg)")
    ap.add_argument("--weights", default=None, help="checkpoint (default: the shipped weights)")
    ap.add_argument("--limit", type=int, default=None, help="first N images only")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--json", default=None, help="also write the metrics here")
    ns = ap.parse_args(argv)
    import torch

    from .model import DEFAULT_WEIGHTS

    torch.set_num_threads(ns.threads)
    model = load_model(ns.weights or DEFAULT_WEIGHTS)
    data = Dataset(ns.data, ns.limit)
    if not len(data):
        raise VtbtError(f"{ns.data}: no images")
    t0 = time.monotonic()
    m = evaluate(model, data, progress=sys.stderr.isatty())
    m.update(command="vtbt eval mask-rcnn " + " ".join(shlex.quote(a) for a in argv), weights=str(ns.weights or DEFAULT_WEIGHTS),
             wall_s=round(time.monotonic() - t0, 1))
    print(report(m))
    if ns.json:
        from .collect import write_json
        from pathlib import Path

        write_json(Path(ns.json), m)
    return 0
