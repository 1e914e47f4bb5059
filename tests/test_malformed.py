"""Every malformed tree in tests/malformed is reported at the right place, with zero tracebacks."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from vtbt.bt.loader import validate_files

HERE = Path(__file__).parent / "malformed"
CASES = sorted(p for p in HERE.glob("*.yaml"))
EXPECT = re.compile(r"^# expect: (\d+):(\d+): (.+)$", re.M)


def test_there_are_at_least_25_malformed_trees():
    assert len(CASES) >= 25


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_each_problem_is_reported_at_its_line_and_column(path, monkeypatch):
    monkeypatch.chdir(HERE.parent.parent)
    rel = str(path.relative_to(HERE.parent.parent))
    expected = [(int(a), int(b), msg) for a, b, msg in EXPECT.findall(path.read_text())]
    assert expected, f"{rel} has no '# expect:' line"
    diags = [d for d in validate_files([rel]) if d.file == rel]
    for line, col, msg in expected:
        hits = [d for d in diags if d.line == line and d.column == col and msg in d.message]
        assert hits, f"expected {rel}:{line}:{col}: {msg}\n got:\n" + "\n".join(map(str, diags))


def test_valid_helper_parts_have_no_errors(monkeypatch):
    monkeypatch.chdir(HERE.parent.parent)
    assert validate_files([str(p.relative_to(HERE.parent.parent)) for p in (HERE / "_parts").glob("*.yaml")]) == []


def test_cli_reports_every_file_without_a_traceback():
    root = HERE.parent.parent
    proc = subprocess.run([sys.executable, "-m", "vtbt.cli", "validate", "tests/malformed"], cwd=root,
                          capture_output=True, text=True, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1
    assert "Traceback" not in out
    for p in CASES:
        assert f"tests/malformed/{p.name}:" in out, p.name
    # every line is file:line:column: error ...
    for line in proc.stdout.splitlines():
        assert re.match(r"^tests/malformed/\S+\.yaml:\d+:\d+: error", line), line
