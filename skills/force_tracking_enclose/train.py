"""``vtbt train tactile-field --data D.npz --out field.pt``: fit N_o to a position-force dataset.

The dataset is an ``.npz`` with ``X`` (M x 2, gripper positions in the hanger plane, m) and ``F``
(M x 2, measured shear, N), as ``vtbt collect`` will write it. The weights are saved with
``torch.save`` (a state dict, loaded back with ``weights_only=True``) beside a model card
``field.json``: the command, the data's SHA-256, seed, epochs and the errors reached.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import torch

from vtbt.errors import VtbtError
from vtbt.training import register_trainer

from .demo import shear_source, shear_unit
from .model import TactileField, train_field


def save_field(model: TactileField, path: str, card: dict) -> None:
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp")
    torch.save(model.state_dict(), tmp)
    os.replace(tmp, out)  # never a half-written checkpoint
    card_path = out.with_suffix(".json")
    tmp = card_path.with_name(f".{card_path.name}.tmp")
    tmp.write_text(json.dumps(card, indent=1))
    os.replace(tmp, card_path)


def load_field(path: str) -> TactileField:
    """``path`` relative to the working directory, else to the project root (as the demonstration)."""
    from .demo import resolve

    try:
        path = str(resolve(path))
    except VtbtError:
        pass  # missing: said below, with the command that makes one
    try:
        state = torch.load(path, weights_only=True, map_location="cpu")
    except FileNotFoundError:
        raise VtbtError(f"no tactile field at {path} (train one: vtbt train tactile-field)") from None
    except Exception as e:  # noqa: BLE001 - a corrupt or foreign file
        raise VtbtError(f"{path}: not a tactile field checkpoint ({type(e).__name__}: {e})") from None
    model = TactileField()
    try:
        model.load_state_dict(state)
    except (RuntimeError, TypeError) as e:
        raise VtbtError(f"{path}: checkpoint does not fit the 3 x 256 tactile field ({e})") from None
    return model.eval()


def field_card(path: str) -> dict:
    """The model card beside a field checkpoint (``field.json``); empty where there is none."""
    from .demo import resolve

    try:
        card = resolve(str(Path(path).with_suffix(".json")))
    except VtbtError:
        return {}
    try:
        doc = json.loads(card.read_text())
    except (OSError, ValueError) as e:
        raise VtbtError(f"{card}: not a model card ({e})") from None
    return doc if isinstance(doc, dict) else {}


def dataset_meta(path: str) -> dict:
    """How a dataset was made (``meta`` of ``vtbt collect tshirt-field``); empty where it says nothing."""
    try:
        with np.load(path) as z:
            doc = json.loads(str(z["meta"])) if "meta" in z.files else {}
    except ValueError as e:
        raise VtbtError(f"{path}: its 'meta' is not JSON ({e})") from None
    return doc if isinstance(doc, dict) else {}


def load_dataset(path: str) -> tuple[np.ndarray, np.ndarray]:
    try:
        with np.load(path) as z:
            X, F = np.asarray(z["X"], float), np.asarray(z["F"], float)
    except FileNotFoundError:
        raise VtbtError(f"no dataset at {path}") from None
    except KeyError as e:
        raise VtbtError(f"{path}: the dataset needs arrays 'X' (M x 2 positions) and 'F' (M x 2 forces); missing {e}") from None
    except (ValueError, OSError) as e:
        raise VtbtError(f"{path}: not an .npz dataset ({e})") from None
    for name, a in (("X", X), ("F", F)):
        if a.ndim != 2 or a.shape[1] != 2:
            raise VtbtError(f"{path}: '{name}' must be M x 2, got {a.shape}")
        if not np.isfinite(a).all():
            raise VtbtError(f"{path}: '{name}' has NaN or infinite values")
    if len(X) != len(F) or len(X) < 6:
        raise VtbtError(f"{path}: need the same number (>= 6) of positions and forces, got {len(X)} and {len(F)}")
    return X, F


@register_trainer("tactile-field", "the T-shirt paper's tactile field N_o from a position-force dataset D")
def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="vtbt train tactile-field")
    ap.add_argument("--data", required=True, help=".npz with X (M x 2, m) and F (M x 2, N)")
    ap.add_argument("--out", required=True, help="checkpoint to write (a .json model card goes beside it)")
    ap.add_argument("--epochs", type=int, default=1500)
    ap.add_argument("--seed", type=int, default=0)
    ns = ap.parse_args(argv)
    X, F = load_dataset(ns.data)
    t0 = time.time()
    model, rep = train_field(X, F, epochs=ns.epochs, seed=ns.seed, progress=sys.stderr.isatty())
    card = {
        "model": "TactileField (MLP 2-256-256-256-2, tanh)",
        "command": "vtbt train tactile-field " + " ".join(argv),
        "data": {"path": ns.data, "sha256": hashlib.sha256(Path(ns.data).read_bytes()).hexdigest(), "samples": len(X)},
        "seed": ns.seed, "epochs": ns.epochs, "train_s": round(time.time() - t0, 2),
        "train_rmse_n": rep.train_rmse_n, "val_rmse_n": rep.val_rmse_n,
        "validation": "4 points linearly interpolated between every other neighbouring sample (the paper)",
        "shear_from": shear_source(dataset_meta(ns.data)),
    }
    save_field(model, ns.out, card)
    print(f"trained on {len(X)} samples in {card['train_s']} s: train RMSE {rep.train_rmse_n:.4f}, "
          f"validation RMSE {rep.val_rmse_n:.4f} ({shear_unit(card['shear_from'])}, as D was read) -> {ns.out} "
          f"(+ {Path(ns.out).with_suffix('.json').name})")
    return 0
