"""Calls flow one way: trees -> skills -> robot interfaces -> backends. Checked on the imports."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).parent.parent
RULES = {  # package -> modules it must never import
    "skills": ("vtbt.backends", "vtbt.runtime"),
    "vtbt/bt": ("vtbt.backends", "vtbt.runtime", "skills"),
    "vtbt/robot": ("vtbt.backends", "vtbt.runtime", "vtbt.bt", "skills"),
    "vtbt/perception": ("vtbt.backends", "vtbt.runtime", "vtbt.bt", "skills"),
    "vtbt/backends": ("skills", "vtbt.bt", "vtbt.runtime"),
}


def _imports(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(), str(path))
    pkg = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the package
                base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                out.append((node.lineno, ".".join(base + ([node.module] if node.module else []))))
            else:
                out.append((node.lineno, node.module or ""))
    return out


def test_no_import_goes_against_the_flow():
    bad = []
    for folder, banned in RULES.items():
        for f in sorted((ROOT / folder).rglob("*.py")):
            for line, mod in _imports(f):
                if any(mod == b or mod.startswith(b + ".") for b in banned):
                    bad.append(f"{f.relative_to(ROOT)}:{line} imports {mod}")
    assert not bad, "\n".join(bad)
