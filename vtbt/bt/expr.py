"""The condition language: a small, safe expression grammar over blackboard values.

Never Python ``eval``: expressions are tokenised, parsed (precedence climbing) and compiled into
closures. What a condition may say::

    {force_n} < 5.0 and not {grasped}
    abs({edge_angle_deg}) <= 10 or {attempts} >= 3
    {mode} == 'auto' and len({grasp_points}) > 0 and {target}[2] > 0.1

Literals: numbers, 'strings' or "strings", true, false, null. Operators, loosest first:
``or``, ``and``, ``not``, comparisons (``== != < <= > >=``, ``in``), ``+ -``, ``* / %``, unary
``-``, indexing ``x[i]``. Functions: abs, min, max, len, round.
"""

from __future__ import annotations

import operator
import re
from dataclasses import dataclass
from typing import Any, Callable

Lookup = Callable[[str], Any]


class ExprError(Exception):
    """Bad expression text; ``offset`` is the 0-based character where the problem starts."""

    def __init__(self, message: str, offset: int):
        super().__init__(message)
        self.message, self.offset = message, offset


class ExprEvalError(Exception):
    """An expression could not be evaluated on the current blackboard (missing key, bad operand)."""


_TOKEN = re.compile(
    r"\s*(?:(?P<num>\d+\.\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|\d+(?:[eE][-+]?\d+)?)"
    r"|(?P<str>'[^'\\]*'|\"[^\"\\]*\")"
    r"|(?P<ref>\{[A-Za-z_][A-Za-z0-9_]*(?:/[A-Za-z_][A-Za-z0-9_]*)*\})"
    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<op>==|!=|<=|>=|<|>|\+|-|\*|/|%|\(|\)|\[|\]|,))"
)

_FUNCS: dict[str, Callable[..., Any]] = {"abs": abs, "min": min, "max": max, "len": len, "round": round}
_CMP = {"==": operator.eq, "!=": operator.ne, "<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge}
_ARITH = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv, "%": operator.mod}
_CONST = {"true": True, "false": False, "null": None}
_KEYWORDS = {"and", "or", "not", "in"}


@dataclass(frozen=True)
class _Tok:
    kind: str
    text: str
    pos: int


def _tokenise(src: str) -> list[_Tok]:
    toks, pos = [], 0
    while pos < len(src):
        if src[pos:].strip() == "":
            break
        m = _TOKEN.match(src, pos)
        if not m or m.end() == pos:
            p = pos + (len(src[pos:]) - len(src[pos:].lstrip()))
            raise ExprError(f"unexpected character {src[p]!r}", p)
        kind = m.lastgroup
        start = m.start(kind)
        toks.append(_Tok(kind, m.group(kind), start))
        pos = m.end()
    toks.append(_Tok("end", "", len(src)))
    return toks


class _Parser:
    """Precedence climbing into (closure, static-type) pairs."""

    def __init__(self, src: str):
        self.src = src
        self.toks = _tokenise(src)
        self.i = 0
        self.keys: list[tuple[str, int]] = []

    def peek(self) -> _Tok:
        return self.toks[self.i]

    def take(self) -> _Tok:
        t = self.toks[self.i]
        self.i += 1
        return t

    def expect(self, text: str) -> None:
        t = self.take()
        if t.text != text:
            raise ExprError(f"expected {text!r}, found {t.text or 'end of expression'!r}", t.pos)

    def parse(self) -> Callable[[Lookup], Any]:
        if self.peek().kind == "end":
            raise ExprError("empty condition", 0)
        f = self.or_()
        t = self.peek()
        if t.kind != "end":
            raise ExprError(f"unexpected {t.text!r}", t.pos)
        return f

    def or_(self):
        left = self.and_()
        while self.peek().text == "or":
            self.take()
            right = self.and_()
            left = (lambda a, b: lambda env: bool(a(env)) or bool(b(env)))(left, right)
        return left

    def and_(self):
        left = self.not_()
        while self.peek().text == "and":
            self.take()
            right = self.not_()
            left = (lambda a, b: lambda env: bool(a(env)) and bool(b(env)))(left, right)
        return left

    def not_(self):
        if self.peek().text == "not":
            self.take()
            inner = self.not_()
            return lambda env: not inner(env)
        return self.cmp()

    def cmp(self):
        left = self.add()
        t = self.peek()
        if t.text in _CMP or t.text == "in":
            self.take()
            right = self.add()
            op = _CMP.get(t.text) or (lambda a, b: a in b)
            f = (lambda a, b, op, sym: lambda env: _apply(op, sym, a(env), b(env)))(left, right, op, t.text)
            if self.peek().text in _CMP:
                raise ExprError("chained comparisons are not allowed; use 'and'", self.peek().pos)
            return f
        return left

    def add(self):
        left = self.mul()
        while self.peek().text in ("+", "-"):
            t = self.take()
            right = self.mul()
            left = (lambda a, b, op, sym: lambda env: _apply(op, sym, a(env), b(env)))(left, right, _ARITH[t.text], t.text)
        return left

    def mul(self):
        left = self.unary()
        while self.peek().text in ("*", "/", "%"):
            t = self.take()
            right = self.unary()
            left = (lambda a, b, op, sym: lambda env: _apply(op, sym, a(env), b(env)))(left, right, _ARITH[t.text], t.text)
        return left

    def unary(self):
        if self.peek().text == "-":
            self.take()
            inner = self.unary()
            return lambda env: _apply(operator.neg, "-", inner(env))
        return self.postfix()

    def postfix(self):
        f = self.atom()
        while self.peek().text == "[":
            self.take()
            idx = self.or_()
            self.expect("]")
            f = (lambda a, b: lambda env: _apply(operator.getitem, "[]", a(env), b(env)))(f, idx)
        return f

    def atom(self):
        t = self.take()
        if t.kind == "num":
            v = float(t.text) if any(c in t.text for c in ".eE") else int(t.text)
            return lambda env: v
        if t.kind == "str":
            s = t.text[1:-1]
            return lambda env: s
        if t.kind == "ref":
            key = t.text[1:-1]
            self.keys.append((key, t.pos))
            return lambda env: env(key)
        if t.kind == "name":
            if t.text in _CONST:
                c = _CONST[t.text]
                return lambda env: c
            if t.text in _FUNCS:
                fn = _FUNCS[t.text]
                self.expect("(")
                args = []
                if self.peek().text != ")":
                    args.append(self.or_())
                    while self.peek().text == ",":
                        self.take()
                        args.append(self.or_())
                self.expect(")")
                return (lambda fn, args, name: lambda env: _apply(fn, name, *[a(env) for a in args]))(fn, args, t.text)
            if t.text in _KEYWORDS:
                raise ExprError(f"'{t.text}' needs an operand before it", t.pos)
            raise ExprError(
                f"unknown name {t.text!r}: blackboard values are written {{{t.text}}}; "
                f"functions are {', '.join(_FUNCS)}",
                t.pos,
            )
        if t.text == "(":
            f = self.or_()
            self.expect(")")
            return f
        raise ExprError(f"unexpected {t.text or 'end of expression'!r}", t.pos)


def _apply(op: Callable[..., Any], sym: str, *args: Any) -> Any:
    try:
        return op(*args)
    except Exception as e:  # noqa: BLE001 - any operand problem is the condition's failure reason
        shown = ", ".join(repr(a) for a in args)
        raise ExprEvalError(f"'{sym}' cannot apply to ({shown}): {e}") from None


@dataclass(frozen=True)
class Expr:
    """A compiled condition. ``keys`` are the blackboard keys it reads, with their offsets."""

    source: str
    keys: tuple[tuple[str, int], ...]
    _fn: Callable[[Lookup], Any]

    def evaluate(self, lookup: Lookup) -> Any:
        return self._fn(lookup)


def compile_expr(source: str) -> Expr:
    """Parse ``source``; raises :class:`ExprError` with the offset of the problem."""
    p = _Parser(source)
    fn = p.parse()
    return Expr(source, tuple(p.keys), fn)
