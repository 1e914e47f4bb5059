"""`vtbt train tactile-field`: a checkpoint that loads safely and predicts what was trained."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from skills.force_tracking_enclose.train import load_dataset, load_field
from vtbt.errors import VtbtError


def _vtbt(*args):
    return subprocess.run([sys.executable, "-m", "vtbt.cli", *args], capture_output=True, text=True, timeout=300)


def test_train_writes_a_safe_checkpoint_and_a_model_card(tmp_path):
    gx, gy = np.meshgrid(np.arange(0.0, 0.11, 0.01), np.arange(0.0, 0.06, 0.01))
    X = np.stack([gx.ravel(), gy.ravel()], 1)
    F = np.stack([-2 * np.tanh(X[:, 0] / 0.05), np.sin(X[:, 1] / 0.03)], 1)
    np.savez(tmp_path / "D.npz", X=X, F=F, meta=np.array(json.dumps({"walk": {"shear_from": "sensor"}})))
    p = _vtbt("train", "tactile-field", "--data", str(tmp_path / "D.npz"), "--out", str(tmp_path / "f.pt"),
              "--epochs", "400", "--seed", "3")
    assert p.returncode == 0, p.stderr
    card = json.loads((tmp_path / "f.json").read_text())
    assert card["seed"] == 3 and card["data"]["samples"] == len(X) and card["val_rmse_n"] < 0.1
    assert card["shear_from"] == "sensor"  # as D was read: a walk reading the other is refused
    model = load_field(str(tmp_path / "f.pt"))  # torch.load(weights_only=True)
    assert np.sqrt(np.mean((model.numpy(X) - F) ** 2)) == pytest.approx(card["train_rmse_n"], rel=1e-3)
    assert not list(tmp_path.glob(".*.tmp"))


def test_bad_datasets_are_named(tmp_path):
    np.savez(tmp_path / "wrong.npz", X=np.zeros((10, 3)), F=np.zeros((10, 2)))
    with pytest.raises(VtbtError, match="'X' must be M x 2"):
        load_dataset(str(tmp_path / "wrong.npz"))
    np.savez(tmp_path / "nof.npz", X=np.zeros((10, 2)))
    with pytest.raises(VtbtError, match="needs arrays 'X'"):
        load_dataset(str(tmp_path / "nof.npz"))
    p = _vtbt("train", "tactile-field", "--data", str(tmp_path / "nof.npz"), "--out", str(tmp_path / "x.pt"))
    assert p.returncode == 2 and "Traceback" not in p.stderr and not (tmp_path / "x.pt").exists()
    p = _vtbt("train", "nope")
    assert p.returncode == 2 and "no 'train' command 'nope'" in p.stderr
    (tmp_path / "junk.pt").write_text("not a checkpoint")
    with pytest.raises(VtbtError, match="not a tactile field checkpoint"):
        load_field(str(tmp_path / "junk.pt"))


def test_the_shipped_field_loads_by_its_project_path_from_any_directory(tmp_path, monkeypatch):
    """Trees name it relative to the project (as the demonstration): `vtbt run` from elsewhere."""
    monkeypatch.chdir(tmp_path)
    model = load_field("skills/force_tracking_enclose/data/field_medium.pt")
    assert sum(p.numel() for p in model.parameters()) > 100_000  # the 3 x 256 MLP
    with pytest.raises(VtbtError, match="no tactile field at nope.pt"):
        load_field("nope.pt")
