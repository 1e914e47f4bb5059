"""``vtbt train mask-rcnn --data DIR --out W.pt``: train the gown segmenter from scratch.

Iterations of ``--batch`` renders (random flips, colour jitter), AdamW with warm-up and cosine
decay, a tqdm progress bar, ``--seed`` for the order, the augmentation and the initial weights. The
checkpoint is the fp16 state dict (``torch.save``; read back with ``weights_only=True``), rewritten
atomically every ``--save-every`` iterations so a long run stopped early still leaves a usable
model. Beside it, ``W.json`` is the model card: the command, the data (folder, image count,
SHA-256 of its annotations.json), seed, iterations, time, the loss curve (mean of the first and last
10 % of steps) and, with ``--eval DIR``, the held-out metrics of ``vtbt eval mask-rcnn``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shlex
import sys
import time
from pathlib import Path

from vtbt.errors import VtbtError
from vtbt.training import register_trainer


def save_checkpoint(model, path: Path, card: dict) -> None:
    import torch

    from .model import state_fp16

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    torch.save(state_fp16(model), tmp)
    os.replace(tmp, path)  # never a half-written checkpoint
    card = dict(card, weights_mb=round(path.stat().st_size / 1e6, 2))
    cp = path.with_suffix(".json")
    tmp = cp.with_name(f".{cp.name}.tmp")
    tmp.write_text(json.dumps(card, indent=1))
    os.replace(tmp, cp)


def loss_summary(history: list[dict]) -> dict:
    n = max(1, len(history) // 10)
    first = sum(h["loss"] for h in history[:n]) / n
    last = sum(h["loss"] for h in history[-n:]) / n
    return {"steps": len(history), "loss_first10pct": round(first, 4), "loss_last10pct": round(last, 4),
            "mask_loss_last10pct": round(sum(h["loss_mask"] for h in history[-n:]) / n, 4)}


@register_trainer("mask-rcnn", "the gown segmenter (collar, edges) from `vtbt collect dressing-seg` renders")
def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="vtbt train mask-rcnn", description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", required=True, help="dataset folder (vtbt collect dressing-seg)")
    ap.add_argument("--out", required=True, help="checkpoint to write (model card W.json beside it)")
    ap.add_argument("--epochs", type=float, default=6.0, help="passes over the data (or --iters)")
    ap.add_argument("--iters", type=int, default=None, help="iterations (overrides --epochs)")
    ap.add_argument("--batch", type=int, default=4)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=2, help="torch threads (the machine has 2 cores)")
    ap.add_argument("--limit", type=int, default=None, help="first N images only")
    ap.add_argument("--save-every", type=int, default=100)
    ap.add_argument("--eval", default=None, metavar="DIR", help="held-out dataset: metrics into the model card")
    ap.add_argument("--init", default=None, metavar="W.pt", help="continue from a checkpoint (its card is kept in this one)")
    ns = ap.parse_args(argv)
    import torch
    from tqdm import tqdm

    from .model import Dataset, build_model, load_model, train

    if ns.batch < 1:
        raise VtbtError("--batch must be >= 1")
    torch.set_num_threads(ns.threads)
    data = Dataset(ns.data, ns.limit)
    if len(data) < 2:
        raise VtbtError(f"{ns.data}: need at least 2 images, found {len(data)}")
    iters = ns.iters if ns.iters is not None else max(1, round(ns.epochs * len(data) / ns.batch))
    torch.manual_seed(ns.seed)
    model = build_model() if ns.init is None else load_model(ns.init)
    out = Path(ns.out)
    card = {
        "model": "Mask R-CNN, MobileNetV3-Large + 96-ch FPN (strides 8-32), GroupNorm, from scratch (weights=None)",
        "classes": ["background", "collar", "edge"], "input": "RGB 240 x 320, min_size/max_size 240/320",
        "command": "vtbt train mask-rcnn " + " ".join(shlex.quote(a) for a in argv),
        "data": {"path": str(ns.data), "images": len(data),
                 "annotations_sha256": hashlib.sha256((Path(ns.data) / "annotations.json").read_bytes()).hexdigest(),
                 "made_by": data.doc.get("info", {}).get("command")},
        "seed": ns.seed, "iters": iters, "batch": ns.batch, "lr": ns.lr, "threads": ns.threads,
        "dtype": "fp16 state dict (cast to fp32 on load)",
    }
    if ns.init is not None:
        init_card = Path(ns.init).with_suffix(".json")
        card["init"] = {"path": str(ns.init), "sha256": hashlib.sha256(Path(ns.init).read_bytes()).hexdigest(),
                        "card": json.loads(init_card.read_text()) if init_card.is_file() else None}
    t0 = time.monotonic()
    history: list[dict] = []

    def progress(k: int, rec: dict) -> None:
        history.append(rec)
        if (k + 1) % ns.save_every == 0 and k + 1 < iters:
            save_checkpoint(model, out, dict(card, status=f"partial: {k + 1}/{iters} iterations",
                                             train_s=round(time.monotonic() - t0, 1), loss=loss_summary(history)))
            model.train()

    with tqdm(total=iters, desc="mask-rcnn", unit="it", disable=None) as bar:
        train(model, data, iters=iters, batch=ns.batch, lr=ns.lr, seed=ns.seed, progress=progress, bar=bar)
    card.update(status="complete", train_s=round(time.monotonic() - t0, 1), loss=loss_summary(history))
    if ns.eval:
        from .evaluate import evaluate

        card["eval"] = dict(evaluate(model, Dataset(ns.eval)), data=str(ns.eval))
    save_checkpoint(model, out, card)
    print(f"{iters} iterations in {card['train_s']} s, loss {card['loss']['loss_first10pct']} -> "
          f"{card['loss']['loss_last10pct']} -> {out} ({card.get('eval', '')})", file=sys.stdout)
    return 0
