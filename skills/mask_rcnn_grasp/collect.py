"""``vtbt collect dressing-seg --out DIR --n N --seed S``: synthetic, labelled renders of the gown.

The data are made by a tree on the simulated dressing station (``robots/dressing_gown``): the
skill ``collect_dressing_seg`` starts a seeded episode through the scene's ``episode`` part (gown
colour, light, hang, fold-over, the user's arm pose), moves both arms to random postures near home,
lets the cloth fall for ``settle_s`` and takes ``shots`` pictures ``shot_gap_s`` apart while it
settles (each one a different cloth shape), then the next episode. Per image it writes

- ``images/NNNNNN.png`` (RGB) and ``depth/NNNNNN.png`` (uint16 millimetres),
- ``labels/NNNNNN.json``: instance masks (COCO uncompressed RLE) of the collar and the two
  back-opening edges (the camera's labelled-region masks: projected, z-buffered cloth triangles),
  the corners' and the grippers' pixels with visibility, the user's shoulder/elbow/hand pixels, the
  clips' (hanging points') pixels, the camera's K and pose, the 3-D ground-truth collar grasp
  point (on the top two rows, 7 cm of collar in from the end clip) and those rows' vertices.

The command runs that tree (``vtbt run``), then assembles ``annotations.json`` (COCO: images,
annotations, categories, plus ``extras`` per image) and ``dataset.json`` (the command line, counts,
ms per image), each written to a temp file and renamed, so a dataset is complete or absent.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from py_trees.common import Status

from skills.common.motion import PartSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.commands import register_command
from vtbt.errors import VtbtError
from vtbt.perception.pinhole import project
from vtbt.robot.interfaces import Arm, Camera, Episode, SceneTruth

from . import coco

NX, NY = 20, 27  # gown grid columns and rows (robots/dressing_gown/scene.xml); vertex = ix * NY + iy


INBOARD_COLUMNS = 2  # the first hand grasps the collar 2 columns (7 cm of cloth) in from the end clip


def gt_collar_grasp(truth: Any) -> np.ndarray:
    """Ground-truth first-hand grasp point near the hanging point: on the collar's top two rows,
    ``INBOARD_COLUMNS`` columns in from the clip at the collar's end (the clip the edge hangs from)."""
    P = truth.vertices["gown"]
    outer = truth.episode["hook_columns"][0]
    ix = outer + INBOARD_COLUMNS if outer == 0 else outer - INBOARD_COLUMNS
    return P[[ix * NY + NY - 2, ix * NY + NY - 1]].mean(axis=0)


def _visible(P: np.ndarray, K: np.ndarray, X_WC: np.ndarray, depth: np.ndarray, tol_m: float = 0.03) -> list:
    """[u, v, visible] per world point: in the image and not hidden (rendered depth agrees)."""
    uv, z = project(P, K, X_WC)
    h, w = depth.shape
    out = []
    for (u, v), zz in zip(uv, z):
        inside = 0 <= u < w and 0 <= v < h and zz > 0
        vis = bool(inside and abs(float(depth[int(v), int(u)]) - zz) < tol_m)
        out.append([round(float(u), 2), round(float(v), 2), int(vis) if inside else 0])
    return out


def write_json(path: Path, obj: Any) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(obj))
    os.replace(tmp, path)


@register_skill("collect_dressing_seg")
class CollectDressingSeg(PartSkill):
    """Write ``n_images`` labelled renders of seeded dressing episodes to ``out_dir``.

    SUCCESS when all are written; FAILURE if the robot lacks the parts. Sim only (needs the
    scene's ``episode`` and ``truth`` parts)."""

    part_param = "camera"
    part_kind = Camera
    params = {
        "camera": Param("str", "front", "RGB-D camera part"),
        "out_dir": Param("str", "data/dressing_seg", "dataset folder"),
        "n_images": Param("int", 10, "images to write", range=(1, None)),
        "seed": Param("int", 0, "first episode's seed (episode k uses seed * 100003 + k)"),
        "settle_s": Param("float", 0.5, "cloth fall before the first picture of an episode", range=(0.0, None)),
        "shots": Param("int", 3, "pictures per episode", range=(1, None)),
        "shot_gap_s": Param("float", 0.4, "robot seconds between pictures", range=(0.0, None)),
        "arm_jitter_rad": Param("float", 0.35, "std of the arms' random postures around home", range=(0.0, None)),
    }
    outputs = {"written": Port("int", "images written")}

    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        robot = self.ctx.robot
        self.episode = robot.part("episode", Episode)
        self.truth = robot.part("truth", SceneTruth)
        self.arms = [robot.part(n, Arm) for n in ("left_arm", "right_arm")]

    def initialise(self) -> None:
        super().initialise()
        self.out = Path(self.p["out_dir"])
        for sub in ("images", "depth", "labels"):
            (self.out / sub).mkdir(parents=True, exist_ok=True)
        self.k = 0  # images written
        self.ep = -1
        self.next_shot = None
        self.shots_left = 0
        self.labels = self.truth.read().labels

    def _new_episode(self) -> None:
        self.ep += 1
        seed = self.p["seed"] * 100003 + self.ep
        self.ep_info = self.episode.reset(seed)
        rng = np.random.default_rng(seed + 7)
        for arm in self.arms:
            q = arm.home + rng.normal(0.0, self.p["arm_jitter_rad"], len(arm.home))
            lo, hi = arm.kinematics.lower, arm.kinematics.upper
            q = np.clip(q, np.where(np.isfinite(lo), lo + 0.05, -np.inf), np.where(np.isfinite(hi), hi - 0.05, np.inf))
            arm.move_joints(q, speed_scale=0.6)
        self.next_shot = self.clock_s() + self.p["settle_s"]
        self.shots_left = self.p["shots"]

    def _shot(self) -> None:
        L = self.labels
        regions = {k: ("gown", L[k]) for k in ("collar", "edge_low", "edge_high")}
        f = self.part.capture(depth=True, regions=regions)
        tr = self.truth.read()
        name = f"{self.k:06d}"
        cv2.imwrite(str(self.out / "images" / f"{name}.png"), cv2.cvtColor(f.rgb, cv2.COLOR_RGB2BGR))
        depth_mm = np.clip(np.nan_to_num(f.depth_m) * 1000.0, 0, 65535).astype(np.uint16)
        cv2.imwrite(str(self.out / "depth" / f"{name}.png"), depth_mm)
        inst = []
        cloth = np.isin(f.segmentation, [k for k, v in f.objects.items() if v == "flex:gown"])
        kernel = np.ones((3, 3), np.uint8)
        for label, cat in (("collar", 1), ("edge_low", 2), ("edge_high", 2)):
            # close the region masks' pinholes (triangles z-buffered at their mean depth), on cloth only
            m = cv2.morphologyEx(f.regions[label].astype(np.uint8), cv2.MORPH_CLOSE, kernel).astype(bool) & cloth
            if m.sum() < 20:  # hidden or out of view: not an instance in this image
                continue
            inst.append({"category_id": cat, "region": label, "segmentation": coco.rle_encode(m),
                         "bbox": coco.bbox(m), "area": int(m.sum()), "iscrowd": 0})
        P = tr.vertices["gown"]
        hooks = tr.episode["hook_columns"]
        clip_pts = np.array([P[ix * NY + NY - 1] for ix in hooks])
        corners = np.array([P[int(L["corner_low"][0])], P[int(L["corner_high"][0])]])
        user = np.array([tr.points[k] for k in ("user_shoulder", "user_elbow", "user_hand")])
        grippers = np.array([tr.points["left_tcp"], tr.points["right_tcp"]])
        g = gt_collar_grasp(tr)
        rec = {
            "file_name": f"images/{name}.png", "depth_file": f"depth/{name}.png", "height": f.rgb.shape[0],
            "width": f.rgb.shape[1], "instances": inst,
            "extras": {
                "episode": self.ep, "episode_info": self.ep_info, "stamp_s": round(float(f.stamp_s), 4),
                "K": f.K.round(6).tolist(), "X_WC": f.X_WC.round(6).tolist(),
                "corners": dict(zip(("low", "high"), _visible(corners, f.K, f.X_WC, f.depth_m))),
                "grippers": dict(zip(("left", "right"), _visible(grippers, f.K, f.X_WC, f.depth_m, 0.1))),
                "user_keypoints": dict(zip(("shoulder", "elbow", "hand"), _visible(user, f.K, f.X_WC, f.depth_m, 0.08))),
                "hanging_points": _visible(clip_pts, f.K, f.X_WC, f.depth_m),
                "collar_grasp_W": g.round(5).tolist(),
                "collar_top_rows_W": P[[ix * NY + iy for ix in range(NX) for iy in (NY - 2, NY - 1)]].round(4).tolist(),
                "collar_grasp_px": _visible(g[None], f.K, f.X_WC, f.depth_m)[0],
            },
        }
        write_json(self.out / "labels" / f"{name}.json", rec)
        self.k += 1

    def update(self) -> Status:
        if self.k >= self.p["n_images"]:
            self.write("written", self.k)
            return Status.SUCCESS
        if self.shots_left == 0:
            self._new_episode()
            return Status.RUNNING
        if self.clock_s() + 1e-9 >= self.next_shot:
            self._shot()
            self.shots_left -= 1
            self.next_shot += self.p["shot_gap_s"]
        return Status.RUNNING


def assemble(out: Path, command: str, elapsed_s: float) -> dict[str, Any]:
    """annotations.json (COCO + extras) and dataset.json from the per-image label files."""
    files = sorted((out / "labels").glob("*.json"))
    if not files:
        raise VtbtError(f"{out}: no labels written")
    images, anns = [], []
    for i, p in enumerate(files):
        rec = json.loads(p.read_text())
        images.append({"id": i, "file_name": rec["file_name"], "depth_file": rec["depth_file"],
                       "height": rec["height"], "width": rec["width"], "extras": rec["extras"]})
        for a in rec["instances"]:
            anns.append(dict(a, id=len(anns) + 1, image_id=i))
    doc = {"info": {"description": "vtbt dressing-seg: synthetic gown renders (robots/dressing_gown)",
                    "command": command, "depth_unit": "mm"},
           "images": images, "annotations": anns, "categories": coco.CATEGORIES}
    write_json(out / "annotations.json", doc)
    meta = {"command": command, "images": len(images), "annotations": len(anns),
            "ms_per_image": round(1000.0 * elapsed_s / len(images), 1), "elapsed_s": round(elapsed_s, 1)}
    write_json(out / "dataset.json", meta)
    return meta


@register_command("collect", "dressing-seg", "synthetic gown renders with COCO masks (collar, edges) and keypoints")
def collect_main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="vtbt collect dressing-seg", description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="dataset folder (created)")
    ap.add_argument("--n", type=int, default=100, help="images")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--shots", type=int, default=3, help="pictures per episode")
    ap.add_argument("--settle", type=float, default=0.5, help="robot seconds of cloth fall before the first picture")
    ap.add_argument("--robot", default="dressing_gown")
    ns = ap.parse_args(argv)
    if ns.n < 1:
        raise VtbtError("--n must be >= 1")
    out = Path(ns.out)
    if (out / "annotations.json").exists():
        raise VtbtError(f"{out} already holds a dataset (annotations.json); choose another --out")
    out.mkdir(parents=True, exist_ok=True)
    command = "vtbt collect dressing-seg " + " ".join(shlex.quote(a) for a in argv)
    tree = {"tree": "collect_dressing_seg", "robot": ns.robot, "tick_hz": 20,
            "root": {"skill": "collect_dressing_seg", "params": {
                "out_dir": str(out), "n_images": ns.n, "seed": ns.seed, "shots": ns.shots, "settle_s": ns.settle}}}
    import yaml

    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="vtbt-collect-") as d:
        path = os.path.join(d, "collect_dressing_seg.yaml")
        with open(path, "w", encoding="utf-8") as fh:
            yaml.safe_dump(tree, fh, sort_keys=False)
        n_ep = -(-ns.n // ns.shots)
        max_time = n_ep * (ns.settle + 0.4 * ns.shots + 0.2) + 10
        cmd = [sys.executable, "-m", "vtbt.cli", "run", path, "--seed", str(ns.seed), "--max-time", str(max_time)]
        rc = subprocess.call(cmd)
    if rc != 0:
        raise VtbtError(f"collection run failed (exit {rc}): {' '.join(cmd)}")
    meta = assemble(out, command, time.monotonic() - t0)
    print(f"{out}: {meta['images']} images, {meta['annotations']} instances, {meta['ms_per_image']} ms/image")
    return 0
