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
    with pytest.raises(VtbtError, match="seed 1 .*--no-demo"):  # the shipped demo is seed 1's
        collect_field(["--seed", "0", "--out", str(out)])
    with pytest.raises(VtbtError, match="another search height"):
        collect_field(["--search-z", "0.45", "--out", str(out)])
    assert not out.exists()
