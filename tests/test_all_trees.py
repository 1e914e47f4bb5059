"""Every shipped tree validates and renders offline (no robot, no backend)."""

from __future__ import annotations

from pathlib import Path

import pytest

from vtbt.bt.loader import load_tree
from vtbt.bt.render import ascii_tree, dot_tree

TREES = sorted((Path(__file__).parent.parent / "trees").rglob("*.yaml"))


@pytest.mark.parametrize("path", TREES, ids=lambda p: p.stem)
def test_tree_validates_and_renders(path):
    tree = load_tree(str(path))
    assert tree.name in ascii_tree(tree)
    assert dot_tree(tree).startswith("digraph")
    tree.build()
