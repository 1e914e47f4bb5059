"""The gown segmenter: a small torchvision Mask R-CNN trained from scratch on the sim's renders.

Design (sized for 2 CPU cores; /work/shared/notes/learning.md):

- Backbone: MobileNetV3-Large features built with ``weights=None`` and **GroupNorm** (8 groups)
  instead of BatchNorm: from scratch, batches of 2-4 make BatchNorm's statistics noise, and
  FrozenBN would freeze untrained statistics. Three levels (strides 8, 16, 32) feed a 96-channel
  FPN (+ max-pool level): the collar band is ~10-25 px tall, stride 8 keeps it resolvable.
- Anchors: one size per level (24, 48, 96, 192 px) x five aspect ratios h/w 0.25 ... 4 (a collar is
  wide and thin, an edge tall and thin).
- Heads: 96-channel RPN, box head 96*7*7 -> 256 -> 256, mask head 4 x 96 convs (GroupNorm), classes
  background / collar / edge. ``min_size`` / ``max_size`` are the camera's 240 / 320: no resize.
- Shipped weights are the fp16 state dict (``torch.save``; loaded with ``weights_only=True``).
"""

from __future__ import annotations

import json
import math
import time
from functools import partial
from pathlib import Path
from typing import Any, Callable

import cv2
import numpy as np
import torch
from torch import nn
from torchvision.models.detection import MaskRCNN
from torchvision.models.detection.anchor_utils import AnchorGenerator
from torchvision.models.detection.backbone_utils import BackboneWithFPN
from torchvision.models.detection.faster_rcnn import FastRCNNPredictor, TwoMLPHead
from torchvision.models.detection.mask_rcnn import MaskRCNNHeads, MaskRCNNPredictor
from torchvision.models.detection.rpn import RPNHead
from torchvision.models.mobilenetv3 import MobileNetV3, _mobilenet_v3_conf
from torchvision.ops import MultiScaleRoIAlign
from torchvision.ops.feature_pyramid_network import LastLevelMaxPool

from vtbt.errors import VtbtError

from . import coco

NUM_CLASSES = 3  # background, collar, edge
HEIGHT, WIDTH = 240, 320
FPN_CH = 96
DEFAULT_WEIGHTS = Path(__file__).resolve().parent / "weights" / "gown_maskrcnn.pt"


def group_norm(channels: int) -> nn.GroupNorm:
    return nn.GroupNorm(math.gcd(8, channels), channels)


def build_model(height: int = HEIGHT, width: int = WIDTH) -> MaskRCNN:
    """The network, untrained (``weights=None`` everywhere: nothing is downloaded)."""
    setting, last = _mobilenet_v3_conf("mobilenet_v3_large")
    net = MobileNetV3(setting, last, norm_layer=group_norm)
    features = net.features
    # stage ends: the blocks that change resolution start a stage; take strides 8, 16, 32
    starts = [i for i, b in enumerate(features) if getattr(b, "_is_cn", False)]
    ends = [s - 1 for s in starts[1:]] + [len(features) - 1]  # last block of strides 8, 16, 32
    ret = {str(i): str(k) for k, i in enumerate(ends[-3:])}
    chans = [_out_channels(features[i]) for i in ends[-3:]]
    backbone = BackboneWithFPN(features, ret, chans, FPN_CH, extra_blocks=LastLevelMaxPool(),
                               norm_layer=group_norm)
    anchors = AnchorGenerator(sizes=((24,), (48,), (96,), (192,)), aspect_ratios=((0.25, 0.5, 1.0, 2.0, 4.0),) * 4)
    levels = ["0", "1", "2"]
    model = MaskRCNN(
        backbone, num_classes=None, min_size=height, max_size=width,
        rpn_anchor_generator=anchors, rpn_head=RPNHead(FPN_CH, 5),
        rpn_pre_nms_top_n_train=600, rpn_post_nms_top_n_train=300,
        rpn_pre_nms_top_n_test=300, rpn_post_nms_top_n_test=100,
        box_roi_pool=MultiScaleRoIAlign(levels, 7, 2), box_head=TwoMLPHead(FPN_CH * 49, 256),
        box_predictor=FastRCNNPredictor(256, NUM_CLASSES), box_batch_size_per_image=128,
        box_detections_per_img=20, box_score_thresh=0.05,
        mask_roi_pool=MultiScaleRoIAlign(levels, 14, 2),
        mask_head=MaskRCNNHeads(FPN_CH, [FPN_CH] * 4, 1, norm_layer=group_norm),
        mask_predictor=MaskRCNNPredictor(FPN_CH, FPN_CH, NUM_CLASSES),
    )
    return model


def _out_channels(block: nn.Module) -> int:
    convs = [m for m in block.modules() if isinstance(m, nn.Conv2d)]
    return convs[-1].out_channels


# ------------------------------------------------------------------------------------ checkpoints
def state_fp16(model: nn.Module) -> dict[str, torch.Tensor]:
    return {k: (v.half() if v.is_floating_point() else v) for k, v in model.state_dict().items()}


def load_model(path: str | Path) -> MaskRCNN:
    """A trained segmenter from a checkpoint written by ``vtbt train mask-rcnn``."""
    path = Path(path)
    try:
        state = torch.load(path, weights_only=True, map_location="cpu")
    except FileNotFoundError:
        raise VtbtError(f"no Mask R-CNN weights at {path} (train them: vtbt train mask-rcnn)") from None
    except Exception as e:  # noqa: BLE001 - a corrupt or foreign file
        raise VtbtError(f"{path}: not a Mask R-CNN checkpoint ({type(e).__name__}: {e})") from None
    if not isinstance(state, dict):
        raise VtbtError(f"{path}: not a state dict")
    model = build_model()
    try:
        model.load_state_dict({k: v.float() if v.is_floating_point() else v for k, v in state.items()})
    except (RuntimeError, TypeError, AttributeError) as e:
        raise VtbtError(f"{path}: checkpoint does not fit this Mask R-CNN ({str(e)[:300]})") from None
    return model.eval()


# ------------------------------------------------------------------------------------------- data
class Dataset:
    """A ``vtbt collect dressing-seg`` folder in memory: RGB, depth (m), instance masks, extras."""

    def __init__(self, root: str | Path, limit: int | None = None):
        self.root = Path(root)
        ann = self.root / "annotations.json"
        try:
            doc = json.loads(ann.read_text())
        except FileNotFoundError:
            raise VtbtError(f"{self.root}: no annotations.json (make one: vtbt collect dressing-seg)") from None
        except json.JSONDecodeError as e:
            raise VtbtError(f"{ann}: not JSON ({e})") from None
        for key in ("images", "annotations"):
            if not isinstance(doc.get(key), list):
                raise VtbtError(f"{ann}: field '{key}' missing or not a list")
        self.doc = doc
        self.images = doc["images"][:limit] if limit else doc["images"]
        by_img: dict[int, list[dict]] = {}
        for a in doc["annotations"]:
            by_img.setdefault(a["image_id"], []).append(a)
        self.anns = by_img
        self.rgb: list[np.ndarray] = []
        for im in self.images:
            p = self.root / im["file_name"]
            img = cv2.imread(str(p), cv2.IMREAD_COLOR)
            if img is None:
                raise VtbtError(f"{ann}: image {im['file_name']} missing or unreadable")
            self.rgb.append(cv2.cvtColor(img, cv2.COLOR_BGR2RGB))

    def __len__(self) -> int:
        return len(self.images)

    def depth(self, i: int) -> np.ndarray:
        im = self.images[i]
        d = cv2.imread(str(self.root / im["depth_file"]), cv2.IMREAD_UNCHANGED)
        if d is None:
            raise VtbtError(f"{self.root}: depth {im['depth_file']} missing or unreadable")
        return d.astype(np.float32) / 1000.0

    def masks(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(labels N, masks N x H x W bool) of image i."""
        anns = self.anns.get(self.images[i]["id"], [])
        if not anns:
            return np.zeros(0, np.int64), np.zeros((0, self.images[i]["height"], self.images[i]["width"]), bool)
        return (np.array([a["category_id"] for a in anns], np.int64),
                np.stack([coco.rle_decode(a["segmentation"]) for a in anns]))

    def sample(self, i: int, flip: bool = False, jitter: np.random.Generator | None = None) -> tuple[torch.Tensor, dict]:
        img = self.rgb[i].astype(np.float32) / 255.0
        labels, masks = self.masks(i)
        if jitter is not None:  # brightness / contrast / per-channel gain
            img = np.clip((img - 0.5) * jitter.uniform(0.8, 1.2) + 0.5 + jitter.uniform(-0.08, 0.08), 0, 1)
            img = np.clip(img * jitter.uniform(0.9, 1.1, 3), 0, 1).astype(np.float32)
        if flip:
            img = img[:, ::-1]
            masks = masks[:, :, ::-1]
        keep = masks.reshape(len(masks), -1).any(1)
        labels, masks = labels[keep], masks[keep]
        boxes = np.zeros((len(masks), 4), np.float32)
        for k, m in enumerate(masks):
            ys, xs = np.nonzero(m)
            boxes[k] = [xs.min(), ys.min(), xs.max() + 1, ys.max() + 1]
        x = torch.from_numpy(np.ascontiguousarray(img.transpose(2, 0, 1)))
        t = {"boxes": torch.from_numpy(boxes), "labels": torch.from_numpy(labels),
             "masks": torch.from_numpy(np.ascontiguousarray(masks).astype(np.uint8))}
        return x, t


# --------------------------------------------------------------------------------------- training
def train(model: MaskRCNN, data: Dataset, *, iters: int, batch: int = 4, lr: float = 1e-3, seed: int = 0,
          warmup: int = 100, progress: Callable[[int, dict], None] | None = None,
          bar: Any = None) -> list[dict[str, float]]:
    """AdamW with linear warm-up and cosine decay; flips and colour jitter. Returns per-step losses."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    params = [p for p in model.parameters() if p.requires_grad]
    opt = torch.optim.AdamW(params, lr=lr, weight_decay=1e-4)

    def lr_at(k: int) -> float:
        if k < warmup:
            return lr * (0.1 + 0.9 * k / warmup)
        return lr * 0.5 * (1 + math.cos(math.pi * (k - warmup) / max(1, iters - warmup)))

    model.train()
    history = []
    order = rng.permutation(len(data))
    pos = 0
    for k in range(iters):
        idx = []
        for _ in range(batch):
            if pos >= len(order):
                order, pos = rng.permutation(len(data)), 0
            idx.append(int(order[pos]))
            pos += 1
        xs, ts = zip(*(data.sample(i, flip=bool(rng.random() < 0.5), jitter=rng) for i in idx))
        for g in opt.param_groups:
            g["lr"] = lr_at(k)
        losses = model(list(xs), list(ts))
        loss = sum(losses.values())
        opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(params, 10.0)
        opt.step()
        rec = {"step": k, "loss": loss.item(), **{n: v.item() for n, v in losses.items()}}
        history.append(rec)
        if bar is not None:
            bar.update(1)
            bar.set_postfix(loss=f"{rec['loss']:.3f}", mask=f"{rec['loss_mask']:.3f}")
        if progress is not None:
            progress(k, rec)
    model.eval()
    return history


# -------------------------------------------------------------------------------------- inference
@torch.no_grad()
def predict(model: MaskRCNN, rgb: np.ndarray, score_thresh: float = 0.3) -> dict[str, np.ndarray]:
    """Detections of one H x W x 3 uint8 image: labels, scores, masks (N x H x W bool, p > 0.5)."""
    x = torch.from_numpy(np.ascontiguousarray(rgb.transpose(2, 0, 1))).float() / 255.0
    out = model([x])[0]
    keep = out["scores"] >= score_thresh
    return {"labels": out["labels"][keep].numpy(), "scores": out["scores"][keep].numpy(),
            "masks": (out["masks"][keep, 0] > 0.5).numpy()}


def timed_predict(model: MaskRCNN, rgb: np.ndarray, score_thresh: float = 0.05) -> tuple[dict, float]:
    t = time.perf_counter()
    r = predict(model, rgb, score_thresh)
    return r, time.perf_counter() - t


def state_size_mb(path: str | Path) -> float:
    return Path(path).stat().st_size / 1e6


__all__ = ["build_model", "load_model", "Dataset", "train", "predict", "state_fp16", "partial"]
