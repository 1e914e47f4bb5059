"""The README's YAML example is a tree that loads and succeeds."""

from __future__ import annotations

import re
from pathlib import Path

README = (Path(__file__).parent.parent / "README.md").read_text()


def test_readme_tree_runs(vtbt_harness, tmp_path):
    block = re.search(r"```yaml\n(.*?)```", README, re.S).group(1)
    (tmp_path / "t.yaml").write_text(block)
    res = vtbt_harness.run_tree(str(tmp_path / "t.yaml"), backend="mujoco")
    assert res.status == "SUCCESS", res.reason
    assert abs(res.outputs["waited"] - 0.5) < 1e-6


def test_readme_commands_are_the_ci_commands():
    first, second = re.search(r"```bash\n(.*?)\n(.*?)\n```", README, re.S).groups()
    ci = (Path(__file__).parent.parent / ".ci" / "run").read_text().splitlines()
    assert second in ci  # CI runs exactly the README's test command
    assert any(line.startswith(first.split(" && MUJOCO_GL")[0]) for line in ci)
