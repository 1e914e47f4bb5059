"""The condition language evaluates what it says and cannot run Python."""

from __future__ import annotations

import pytest

from vtbt.bt.expr import ExprError, ExprEvalError, compile_expr

BB = {"force_n": 3.5, "mode": "auto", "pts": [1, 2, 3], "ok": True, "n": 4}


@pytest.mark.parametrize("src,want", [
    ("{force_n} < 5", True),
    ("{force_n} >= 5 or {mode} == 'auto'", True),
    ("not {ok}", False),
    ("abs(-{force_n}) == 3.5", True),
    ("{n} % 3 == 1 and {n} / 2 == 2", True),
    ("len({pts}) == 3 and {pts}[0] + {pts}[2] == 4", True),
    ("2 in {pts}", True),
    ("max({n}, 10) - min(1, {n}) == 9", True),
    ("({n} + 1) * 2 == 10", True),
    ("-{n} < 0", True),
    ('{mode} != "manual"', True),
    ("{missing} == null or true", None),
])
def test_evaluates(src, want):
    e = compile_expr(src)
    if want is None:
        with pytest.raises(ExprEvalError):
            e.evaluate(BB.__getitem__ if "missing" not in src else lambda k: (_ for _ in ()).throw(ExprEvalError(k)))
    else:
        assert e.evaluate(BB.__getitem__) is want


@pytest.mark.parametrize("src,offset", [
    ("__import__('os').system('ls')", 16),
    ("__import__('os')", 0),
    ("{x}.__class__", 3),
    ("{x} < ", 6),
    ("open('f')", 0),
    ("1 < {x} < 3", 8),
    ("{x} = 3", 4),
    ("", 0),
])
def test_rejects(src, offset):
    with pytest.raises(ExprError) as e:
        compile_expr(src)
    assert e.value.offset == offset


def test_operand_errors_are_evaluation_errors():
    with pytest.raises(ExprEvalError, match="cannot apply"):
        compile_expr("{mode} < 3").evaluate(BB.__getitem__)
