"""`vtbt bench hanging`'s pieces that need no simulation: the tree it runs and the table it prints."""

from __future__ import annotations

from skills.force_tracking_enclose.bench import _table, tree_for, verdict_of, walk_node
from skills.force_tracking_enclose.collect import task_tree, walk_nodes


def test_the_bench_tree_is_the_task_tree_with_the_method_and_the_search_height_changed():
    doc = task_tree()
    out = tree_for(doc, "fixed", -0.015)
    assert walk_node(out)["params"]["method"] == "fixed"
    walks = walk_nodes(out)  # every walk of the tree (the shipped one has one: no walk again since the 20 N pinch)
    assert [w["name"] for w in walks] == ["walk"] and all(w["params"]["method"] == "fixed" for w in walks)
    assert [w["params"]["method"] for w in walk_nodes(doc)] == ["tracking"]  # the shipped tree is untouched
    for k in ("ready", "search_left", "search_right", "wide_left", "wide_right"):
        a, b = doc["blackboard"][k], out["blackboard"][k]
        assert a[:2] == b[:2] and abs(b[2] - (a[2] - 0.015)) < 1e-9


def test_table_counts_successes_and_averages_margins_per_method():
    def run(ok, margin, peak, top=()):
        return {"success": ok, "margin_m": margin, "peak_force_px": peak, "collar_at_top": list(top)}

    results = {"medium": {"proposed": [run(True, 0.03, 5.0, ["inside"]), run(True, 0.05, 7.5)],
                          "fixed": [run(False, None, 9.0, ["short"]), run(True, 0.01, 11.0),
                                    run(False, 0.02, 8.0, ["behind", "short"])]}}
    text = _table(results, ["medium"], 2, 12.0)
    row = next(line for line in text.splitlines() if line.startswith("medium")).split()
    assert row[:7] == ["medium", "2/2", "4.0", "cm", "1/3", "1.5", "cm"]
    assert "7.50 px (limit 12)" in text
    assert text.splitlines()[-1] == "  medium fixed: short 2"  # the last walk's, failed runs only
    # how the failed runs' walks ended, where the run recorded it (a slip of the pinch says so first)
    results["medium"]["fixed"][0].update(stopped_by="force_limit", slipped=False)
    results["medium"]["fixed"][2].update(stopped_by="end", slipped=True)
    results["medium"]["proposed"][1].update(stopped_by="end", slipped=False)  # hung: not listed
    text = _table(results, ["medium"], 2, 12.0)
    assert text.splitlines()[-2:] == ["failed runs, how the walk ended (end, force_limit, held_back, motion, timeout, "
                                      "slipped):", "  medium fixed: force_limit 1, slipped 1"]
    assert "shear force estimate" not in text  # no run recorded the pad's own estimate
    results["medium"]["proposed"][0]["peak_shear_n"] = 21.5
    results["medium"]["fixed"][1]["peak_shear_n"] = 40.0  # the fixed path's: not the proposed column
    text = _table(results, ["medium"], 2, 12.0)
    assert "  medium: 21.5 N (1 of 2 runs)" in text.splitlines()


def test_a_kept_run_is_reused_only_under_the_same_key(tmp_path):
    from skills.force_tracking_enclose.bench import cached_run, run_key

    doc = task_tree()
    setup = "robots/tshirt_hanging/setup.yaml"
    key = run_key(doc, setup, [], 3)
    assert key == run_key(doc, setup, [], 3)
    assert key != run_key(doc, setup, [], 4)
    assert key != run_key(tree_for(doc, "fixed", 0.0), setup, [], 3)
    calls = []

    def run(value):
        calls.append(value)
        return {"success": value}

    assert cached_run(tmp_path, "medium_fixed_3", key, lambda: run(True)) == {"success": True}
    assert cached_run(tmp_path, "medium_fixed_3", key, lambda: run(False)) == {"success": True}  # kept
    assert cached_run(tmp_path, "medium_fixed_3", "other", lambda: run(False)) == {"success": False}  # rerun
    assert calls == [True, False]


def test_the_timed_tracker_is_set_up_as_the_tree_sets_it():
    from skills.force_tracking_enclose.behaviour import tracker_options

    params = walk_node(task_tree())["params"]
    opts = tracker_options(params)
    assert opts["horizon"] == params["horizon"] and opts["above_px"] == params["above_px"]
    assert tracker_options({})["above_px"] is None and tracker_options({})["forget"] == 1.0  # the paper's defaults


def test_a_runs_verdict_is_what_vtbt_said_of_the_outcome():
    said = ("libEGL warning: something\nFAILURE: 'hang_tshirt' after 9000 ticks, 180.000 s robot time (600.0 s wall)\n"
            "  failed: hang_tshirt/hangs_on_both_arms: hanger arms inside the shirt: left 0%, right 100%\n"
            "  log: runs/hang_tshirt-20261218-024408/events.jsonl  (vtbt log runs/hang_tshirt-20261218-024408)")
    v = verdict_of(said)
    assert v.startswith("FAILURE: 'hang_tshirt'") and v.endswith("left 0%, right 100%")
    assert "log:" not in v and "warning" not in v


def test_a_kept_run_is_keyed_to_its_own_shirt_and_not_the_others(tmp_path):
    """Regenerating one shirt's start state reruns that shirt's kept runs only."""
    import shutil
    from pathlib import Path

    from skills.force_tracking_enclose.bench import other_shirts, run_key

    robots = Path(__file__).resolve().parents[3] / "robots"
    station = tmp_path / "robots" / "tshirt_hanging"
    shutil.copytree(robots / "tshirt_hanging", station)
    (tmp_path / "robots" / "kinova_gen3_2f140").symlink_to(robots / "kinova_gen3_2f140")
    doc = task_tree()

    def keys() -> dict[str, str]:
        return {"medium": run_key(doc, str(station / "setup.yaml"), [], 0, skip=other_shirts("medium")),
                "soft_small": run_key(doc, str(station / "soft_small.yaml"), [], 0, skip=other_shirts("soft_small")),
                "everything": run_key(doc, str(station / "setup.yaml"), [], 0)}

    before = keys()
    with open(station / "start_soft_small.npz", "ab") as f:
        f.write(b"\0")
    after = keys()
    assert after["medium"] == before["medium"]
    assert after["soft_small"] != before["soft_small"] and after["everything"] != before["everything"]
    (station / "episode.py").write_text((station / "episode.py").read_text() + "\n")  # shared by all: all rerun
    assert keys()["medium"] != after["medium"]
