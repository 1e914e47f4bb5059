"""The data generator writes valid COCO annotations; the small model trains (its loss falls); bad
input is a clear error. One tiny dataset (4 renders, ~20 s) is shared by the module."""

from __future__ import annotations

import json

import numpy as np
import pytest

from skills.mask_rcnn_grasp import coco
from skills.mask_rcnn_grasp.collect import collect_main
from vtbt.perception.pinhole import backproject
from vtbt.errors import VtbtError


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    out = tmp_path_factory.mktemp("seg") / "ds"
    assert collect_main(["--out", str(out), "--n", "4", "--seed", "5", "--shots", "2"]) == 0
    return out


def test_collector_writes_coco_annotations(dataset):
    doc = json.loads((dataset / "annotations.json").read_text())
    meta = json.loads((dataset / "dataset.json").read_text())
    assert meta["command"] == f"vtbt collect dressing-seg --out {dataset} --n 4 --seed 5 --shots 2"
    assert doc["info"]["command"] == meta["command"] and meta["images"] == 4 and meta["ms_per_image"] > 0
    assert [c["name"] for c in doc["categories"]] == ["collar", "edge"]
    assert len(doc["images"]) == 4
    ids = {im["id"] for im in doc["images"]}
    per_image: dict[int, list] = {}
    for a in doc["annotations"]:
        assert a["image_id"] in ids and a["category_id"] in (1, 2) and a["iscrowd"] == 0
        m = coco.rle_decode(a["segmentation"])
        assert m.shape == (240, 320) and m.sum() == a["area"] > 0
        assert a["bbox"] == coco.bbox(m)
        per_image.setdefault(a["image_id"], []).append(a)
    for im in doc["images"]:
        assert (dataset / im["file_name"]).is_file() and (dataset / im["depth_file"]).is_file()
        ex = im["extras"]
        for group, names in (("corners", ("low", "high")), ("grippers", ("left", "right")),
                             ("user_keypoints", ("shoulder", "elbow", "hand"))):
            assert set(ex[group]) == set(names)
            for u, v, vis in ex[group].values():
                assert vis in (0, 1) and (not vis or (0 <= u < 320 and 0 <= v < 240))
        assert len(ex["hanging_points"]) == 2 and len(ex["collar_grasp_W"]) == 3
        cats = [a["category_id"] for a in per_image.get(im["id"], [])]
        assert cats.count(1) == 1, "the collar hangs in view in every episode"


def test_collar_mask_is_where_the_collar_is(dataset):
    """Back-projected with the stored depth, the collar mask lies on the gown's top rows, near the
    simulator's ground-truth grasp point (not anywhere else on the cloth)."""
    import cv2

    doc = json.loads((dataset / "annotations.json").read_text())
    im = doc["images"][0]
    ex = im["extras"]
    a = next(a for a in doc["annotations"] if a["image_id"] == im["id"] and a["category_id"] == 1)
    depth = cv2.imread(str(dataset / im["depth_file"]), cv2.IMREAD_UNCHANGED).astype(np.float32) / 1000
    P = backproject(coco.rle_decode(a["segmentation"]), depth, np.array(ex["K"]), np.array(ex["X_WC"]))
    g = np.array(ex["collar_grasp_W"])
    assert np.percentile(P[:, 2], 95) > g[2] - 0.03  # the collar's top reaches the clips' height
    assert np.median(np.abs(P[:, 0] - g[0])) < 0.05  # in the hanging cloth's plane


def test_collector_refuses_an_existing_dataset(dataset):
    with pytest.raises(VtbtError, match="already holds a dataset"):
        collect_main(["--out", str(dataset), "--n", "1"])


def test_training_lowers_the_loss_and_checkpoint_round_trips(dataset, tmp_path):
    import torch

    from skills.mask_rcnn_grasp.model import Dataset, build_model, load_model, predict, train
    from skills.mask_rcnn_grasp.train import main as train_main

    torch.set_num_threads(2)
    data = Dataset(dataset)
    torch.manual_seed(0)
    model = build_model()
    hist = train(model, data, iters=16, batch=2, lr=1e-3, seed=0, warmup=4)
    losses = [h["loss"] for h in hist]
    first, last = np.mean(losses[:4]), np.mean(losses[-4:])
    assert last < 0.8 * first, f"loss did not fall: {np.round(losses, 3).tolist()}"
    # the command: checkpoint + model card, loaded back with weights_only
    w = tmp_path / "w.pt"
    assert train_main(["--data", str(dataset), "--out", str(w), "--iters", "3", "--batch", "2", "--seed", "1"]) == 0
    card = json.loads(w.with_suffix(".json").read_text())
    assert card["status"] == "complete" and card["iters"] == 3 and card["data"]["images"] == 4
    assert len(card["data"]["annotations_sha256"]) == 64 and card["weights_mb"] < 20
    assert card["command"].startswith("vtbt train mask-rcnn --data")
    m2 = load_model(w)
    out = predict(m2, data.rgb[0], score_thresh=0.0)
    assert out["masks"].shape[1:] == (240, 320)


def test_bad_checkpoint_and_dataset_are_clear_errors(tmp_path):
    from skills.mask_rcnn_grasp.model import Dataset, load_model

    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(VtbtError, match="not a Mask R-CNN checkpoint"):
        load_model(bad)
    with pytest.raises(VtbtError, match="no Mask R-CNN weights"):
        load_model(tmp_path / "missing.pt")
    with pytest.raises(VtbtError, match="no annotations.json"):
        Dataset(tmp_path)
    (tmp_path / "annotations.json").write_text('{"images": 3}')
    with pytest.raises(VtbtError, match="'images' missing or not a list"):
        Dataset(tmp_path)
