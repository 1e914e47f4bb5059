"""Subtrees: port remapping, a scoped blackboard per include, and trees used as skills."""

from __future__ import annotations

from pathlib import Path

import py_trees

from vtbt.bt.loader import load_tree

HERE = Path(__file__).parent / "trees_ok"


def test_each_include_has_its_own_scope_and_outputs_flow_out(vtbt_harness, monkeypatch):
    monkeypatch.chdir(HERE)
    res = vtbt_harness.run_tree(str(HERE / "uses_counter.yaml"))
    assert res.status == "SUCCESS", res.reason
    bb = res.blackboard
    assert bb["/private"] == 0  # the parent's key of the same name is untouched
    assert bb["/left/private"] == 11 and bb["/right/private"] == 11
    assert bb["/left_count"] == 11


def test_tree_is_a_real_py_trees_tree():
    tree = load_tree(str(HERE / "uses_counter.yaml"))
    root = tree.build()
    assert isinstance(root, py_trees.behaviour.Behaviour)
    names = [n.name for n in root.iterate()]
    assert "left" in names and "bump_private" in names
    text = py_trees.display.unicode_tree(root)  # py_trees' own tools work on it
    assert "bump_private" in text
    bt = py_trees.trees.BehaviourTree(root)
    bt.tick()  # tickable without the vtbt runner (clock-free nodes)


def test_literal_and_default_inputs_reach_the_subtree(vtbt_harness, tmp_path):
    (tmp_path / "sub.yaml").write_text(
        "tree: sub\nports:\n  inputs: {n: int, by: {type: int, default: 5}}\n  outputs: {out: int}\n"
        "root:\n  skill: increment\n  inputs: {value: \"{n}\"}\n  outputs: {result: \"{out}\"}\n")
    (tmp_path / "main.yaml").write_text(
        "tree: main\nroot:\n  sequence:\n    - include: sub.yaml\n      inputs: {n: 41}\n"
        "      outputs: {out: \"{answer}\"}\n    - condition: \"{answer} == 42\"\n")
    res = vtbt_harness.run_tree(str(tmp_path / "main.yaml"))
    assert res.status == "SUCCESS", res.reason
