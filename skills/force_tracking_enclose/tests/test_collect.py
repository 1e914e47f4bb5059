"""``vtbt collect tshirt-field``'s checks that come before an hour of simulation."""

from __future__ import annotations

import pytest

from skills.force_tracking_enclose.collect import _shifts, collect_field
from vtbt.errors import VtbtError


def test_shifts_parse_and_bad_ones_are_named():
    assert _shifts("0.03,0 -0.03,0 0,0.02") == [(0.03, 0.0), (-0.03, 0.0), (0.0, 0.02)]
    for bad in ("", "0.03", "0.03,0,1", "a,b"):
        with pytest.raises(VtbtError, match="--shifts"):
            _shifts(bad)


def test_the_demonstration_stands_for_the_zero_shift_only_if_made_the_same_way(tmp_path):
    out = tmp_path / "D.npz"
    with pytest.raises(VtbtError, match="seed 8 .*--no-demo"):  # the shipped demo is seed 8's
        collect_field(["--seed", "0", "--out", str(out)])
    with pytest.raises(VtbtError, match="another search height"):
        collect_field(["--search-z", "0.45", "--out", str(out)])
    assert not out.exists()


def test_walks_and_the_demonstration_make_one_dataset(tmp_path, monkeypatch):
    """The assembly, with each walk's tree run stood in for by what a stopped walk returns."""
    import json

    import numpy as np

    from skills.force_tracking_enclose import collect
    from skills.force_tracking_enclose.demo import load_demo, resolve

    with np.load(resolve(collect.DEMO)) as z:
        gx, gy, gz = json.loads(str(z["meta"]))["x_grasp"]  # the walks grasp where the demonstration did

    def fake_run(doc, robot, seed, max_time_s):
        walk = collect.skill_node(doc["root"], "walk_shifted")
        dx, dz = walk["params"]["offset_m"]
        T = [[gx + dx - 0.01 * k, gz + dz] for k in range(3)]  # three waypoints, then the limit
        if dz:  # this one: four, and the shirt slipped out of the pinch (the watch beside the walk saw it)
            T.append([gx + dx - 0.03, gz + dz])
            return 0, {"x_grasp": [gx, gy, gz], "trajectory": T, "forces": [[-1.0, 0.0]] * 3 + [[0.0, 0.0]],
                       "slipped": True}, ""
        return 0, {"x_grasp": [gx, gy, gz], "trajectory": T, "forces": [[-1.0, 0.0]] * 3, "slipped": False}, ""

    monkeypatch.setattr(collect, "run_tree", fake_run)
    out = tmp_path / "D.npz"
    assert collect_field(["--shifts", "0.03,0 0,-0.03", "--out", str(out)]) == 0
    X_d, _ = load_demo(collect.DEMO)
    with np.load(out) as z:
        X, meta = z["X"], json.loads(str(z["meta"]))
    assert len(X) == len(X_d) + 6
    assert np.allclose(X[len(X_d)], [0.03, 0.0]) and np.allclose(X[-1], [-0.02, -0.03])  # relative to the grasp
    assert [w["shift_m"] for w in meta["walks"]] == [[0.0, 0.0], [0.03, 0.0], [0.0, -0.03]]
    assert [w.get("slipped") for w in meta["walks"]] == [None, False, True]  # its empty pinch's reading left out


def tree_walking(tmp_path, monkeypatch, **params):
    """The task tree with its walk's params changed, put in collect's place: (the doc, its walk node, the file)."""
    import yaml

    from skills.force_tracking_enclose import collect

    doc = collect.task_tree()
    walk = collect.walk_node(doc)
    walk["params"].update(params)
    tree = tmp_path / "tree.yaml"
    tree.write_text(yaml.safe_dump(doc))
    monkeypatch.setattr(collect, "TREE", str(tree))
    return doc, walk, tree


def test_the_walks_take_the_task_trees_limit_and_plane(tmp_path, monkeypatch):
    """D and the demonstration are walked as the task walks: another plane reads other shear."""
    import json

    import numpy as np
    import yaml

    from skills.force_tracking_enclose import collect

    doc, walk, tree = tree_walking(tmp_path, monkeypatch, force_limit_px=9.5, plane_y=0.021)
    assert collect.tree_walk_params()["waypoint_tolerance_m"] == 0.02  # the shipped tree lets a shirt drag the arm
    walk["params"]["waypoint_tolerance_m"] = 0.01                        # 2 cm off a waypoint: the demonstration too
    tree.write_text(yaml.safe_dump(doc))
    assert collect.tree_walk_params()["waypoint_tolerance_m"] == 0.01
    del walk["params"]["waypoint_tolerance_m"]
    tree.write_text(yaml.safe_dump(doc))
    assert collect.tree_walk_params() == {"force_limit_px": 9.5, "plane_y": 0.021, "shear_from": "markers"}
    seen = []

    def fake_run(doc, robot, seed, max_time_s):
        seen.append(collect.skill_node(doc["root"], "walk_shifted"))
        seen.append(collect.skill_node(doc["root"], "still_pinched"))
        return 0, {"x_grasp": [0.7, -0.03, 0.46], "trajectory": [[0.73, 0.46]], "forces": [[0.5, 0.0]]}, ""

    monkeypatch.setattr(collect, "run_tree", fake_run)
    assert collect.collect_field(["--shifts", "0.03,0", "--no-demo", "--out", str(tmp_path / "D.npz")]) == 0
    assert seen[0]["params"]["plane_y"] == 0.021 and seen[0]["params"]["force_limit_px"] == 9.5
    tree_watch = collect.skill_node(doc["root"], "still_pinched")  # the tree's own watch, writing where D reads it
    assert seen[1]["params"] == tree_watch["params"] and seen[1]["outputs"] == {"slipped": "{slipped}"}
    seen.clear()
    out = tmp_path / "D_sensor.npz"
    assert collect.collect_field(["--shifts", "0.03,0", "--no-demo", "--shear-from", "sensor", "--out", str(out)]) == 0
    assert seen[0]["params"]["shear_from"] == "sensor"  # the walk reads the pad's shear estimate, and D says so
    with np.load(out) as z:
        assert json.loads(str(z["meta"]))["walk"]["shear_from"] == "sensor"
    walk["params"]["plane_y"] = 0.015  # the shipped demonstration's plane: only how it read its shear differs
    tree.write_text(yaml.safe_dump(doc))
    with pytest.raises(VtbtError, match=r"demo_medium.npz read its shear from markers; .* reads shear_from sensor"):
        collect.collect_field(["--shifts", "0.03,0", "--shear-from", "sensor", "--out", str(tmp_path / "D2.npz")])
    assert not (tmp_path / "D2.npz").exists()
    del walk["params"]["force_limit_px"]
    tree.write_text(yaml.safe_dump(doc))
    with pytest.raises(VtbtError, match="force_limit_px"):
        collect.tree_walk_params()


def test_a_demonstration_walked_in_another_plane_is_refused(tmp_path, monkeypatch):
    from skills.force_tracking_enclose import collect

    tree_walking(tmp_path, monkeypatch, plane_y=0.021)
    out = tmp_path / "D.npz"
    with pytest.raises(VtbtError, match="walked in the plane"):
        collect.collect_field(["--out", str(out)])
    assert not out.exists()
