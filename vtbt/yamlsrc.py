"""YAML with positions: safe loading (libyaml) that remembers where each value was.

Tree validation must point at the line that is wrong, so the loader keeps a position for every
mapping key, mapping value and list item. Values are built straight from libyaml's event stream
(PyYAML's composer and constructor cost 5x more); scalars are resolved with PyYAML's own YAML 1.1
rules, and only the safe schema is accepted: no Python tags.
"""

from __future__ import annotations

import gc
from typing import Any, NamedTuple

import yaml
from yaml.constructor import SafeConstructor
from yaml.resolver import Resolver

try:  # libyaml: ~6x faster than the pure-Python parser, same positions
    from yaml import CSafeLoader as _Loader
except ImportError:  # pragma: no cover - PyYAML without libyaml
    from yaml import SafeLoader as _Loader  # type: ignore[assignment]


class Mark(NamedTuple):
    """1-based position in a file."""

    file: str
    line: int
    column: int


_QUOTED = ("'", '"')


class LMap(dict):
    """A mapping that knows where it, each key and each value stand in the file."""

    __slots__ = ("file", "pos", "key_pos", "value_pos")

    @property
    def mark(self) -> Mark:
        return Mark(self.file, self.pos[0] + 1, self.pos[1] + 1)

    def kmark(self, key: str) -> Mark:
        ev = self.key_pos.get(key)
        return self.mark if ev is None else _event_mark(self.file, ev)

    def vmark(self, key: str) -> Mark:
        ev = self.value_pos.get(key)
        return self.mark if ev is None else _event_mark(self.file, ev)


class LList(list):
    """A sequence that knows where it and each item stand in the file."""

    __slots__ = ("file", "pos", "item_pos")

    @property
    def mark(self) -> Mark:
        return Mark(self.file, self.pos[0] + 1, self.pos[1] + 1)

    def imark(self, i: int) -> Mark:
        return _event_mark(self.file, self.item_pos[i]) if i < len(self.item_pos) else self.mark


def _event_mark(file: str, ev: Any) -> Mark:
    """Where an event's content starts (after the opening quote of a quoted scalar)."""
    m = ev.start_mark
    return Mark(file, m.line + 1, m.column + 1 + (getattr(ev, "style", None) in _QUOTED))


def new_map(file: str, pos: tuple[int, int] = (0, 0)) -> LMap:
    m = LMap()
    m.file, m.pos, m.key_pos, m.value_pos = file, pos, {}, {}
    return m


class YamlSyntaxError(Exception):
    def __init__(self, mark: Mark, message: str):
        self.mark, self.message = mark, message
        super().__init__(message)


_P = "tag:yaml.org,2002:"
_RESOLVER = Resolver()
_IMPLICIT_FIRST = set(Resolver.yaml_implicit_resolvers)
_CONSTRUCT = SafeConstructor()
_SAFE_TAGS = {_P + t for t in ("str", "int", "float", "bool", "null")}
_E = yaml.events
_SCALAR = _E.ScalarEvent


def _scalar(ev: Any, file: str) -> Any:
    v = ev.value
    tag = ev.tag
    if tag is None or tag == "!":
        if ev.style:  # quoted or block scalar: a string
            return v
        if v and v[0] not in _IMPLICIT_FIRST:
            return v
        tag = _RESOLVER.resolve(yaml.ScalarNode, v, ev.implicit)
    elif tag not in _SAFE_TAGS:
        m = ev.start_mark
        raise YamlSyntaxError(Mark(file, m.line + 1, m.column + 1), f"YAML tag {tag!r} is not allowed (safe schema only)")
    if tag == _P + "str":
        return v
    if tag == _P + "int":
        try:
            return int(v)
        except ValueError:
            return _CONSTRUCT.construct_yaml_int(yaml.ScalarNode(tag, v))
    if tag == _P + "float":
        try:
            return float(v)
        except ValueError:
            return _CONSTRUCT.construct_yaml_float(yaml.ScalarNode(tag, v))
    if tag == _P + "bool":
        return v.lower() in ("true", "yes", "on")
    if tag == _P + "null":
        return None
    m = ev.start_mark  # timestamps, binary...: not part of a tree
    raise YamlSyntaxError(Mark(file, m.line + 1, m.column + 1), f"YAML value of type {tag!r} is not allowed")


class _Builder:
    def __init__(self, text: str, file: str):
        self.file = file
        self.parser = _Loader(text)
        self.anchors: dict[str, Any] = {}
        self.duplicates: list[tuple[Mark, str]] = []

    def value(self, ev: Any) -> Any:
        cls = ev.__class__
        if cls is _E.ScalarEvent:
            out = _scalar(ev, self.file)
        elif cls is _E.MappingStartEvent:
            out = self.mapping(ev)
        elif cls is _E.SequenceStartEvent:
            out = self.sequence(ev)
        elif cls is _E.AliasEvent:
            try:
                return self.anchors[ev.anchor]
            except KeyError:
                m = ev.start_mark
                raise YamlSyntaxError(Mark(self.file, m.line + 1, m.column + 1), f"unknown alias *{ev.anchor}") from None
        else:  # pragma: no cover - libyaml guarantees the grammar
            m = ev.start_mark
            raise YamlSyntaxError(Mark(self.file, m.line + 1, m.column + 1), f"unexpected YAML event {cls.__name__}")
        if ev.anchor is not None:
            self.anchors[ev.anchor] = out
        return out

    def mapping(self, start: Any) -> LMap:
        if start.tag not in (None, "!", _P + "map"):
            m = start.start_mark
            raise YamlSyntaxError(Mark(self.file, m.line + 1, m.column + 1), f"YAML tag {start.tag!r} is not allowed (safe schema only)")
        sm = start.start_mark
        out = new_map(self.file, (sm.line, sm.column))
        kpos, vpos = out.key_pos, out.value_pos
        get = self.parser.get_event
        while True:
            kev = get()
            if kev.__class__ is _E.MappingEndEvent:
                return out
            km = kev.start_mark
            if kev.__class__ is not _E.ScalarEvent:
                raise YamlSyntaxError(Mark(self.file, km.line + 1, km.column + 1), "mapping keys must be plain words")
            if kev.value == "<<" and not kev.style:
                raise YamlSyntaxError(Mark(self.file, km.line + 1, km.column + 1),
                                      "YAML merge keys ('<<') are not supported")
            kv = kev.value
            if kev.tag is None and kv and (kev.style or kv[0] not in _IMPLICIT_FIRST):
                key = kv  # fast path: a plain word
            else:
                key = _scalar(kev, self.file)
                key = key if isinstance(key, str) else str(key)
            vev = get()
            if vev.__class__ is _SCALAR and vev.anchor is None and vev.tag is None and vev.value and (
                    vev.style or vev.value[0] not in _IMPLICIT_FIRST):
                val = vev.value
            else:
                val = self.value(vev)
            if key in out:
                self.duplicates.append((Mark(self.file, km.line + 1, km.column + 1),
                                        f"duplicate key '{key}' (first at line {kpos[key].start_mark.line + 1})"))
                continue
            out[key] = val
            kpos[key] = kev  # positions are read from the events only when an error needs them
            vpos[key] = vev

    def sequence(self, start: Any) -> LList:
        if start.tag not in (None, "!", _P + "seq"):
            m = start.start_mark
            raise YamlSyntaxError(Mark(self.file, m.line + 1, m.column + 1), f"YAML tag {start.tag!r} is not allowed (safe schema only)")
        out = LList()
        sm = start.start_mark
        out.file, out.pos, out.item_pos = self.file, (sm.line, sm.column), []
        get = self.parser.get_event
        while True:
            ev = get()
            if ev.__class__ is _E.SequenceEndEvent:
                return out
            out.item_pos.append(ev)
            out.append(self.value(ev))

    def document(self) -> Any:
        get = self.parser.get_event
        get()  # StreamStart
        ev = get()
        if ev.__class__ is _E.StreamEndEvent:
            return None
        root = self.value(get())  # after DocumentStart
        get()  # DocumentEnd
        ev = get()
        if ev.__class__ is not _E.StreamEndEvent:
            m = ev.start_mark
            raise YamlSyntaxError(Mark(self.file, m.line + 1, m.column + 1),
                                  "more than one YAML document ('---'); a tree file holds one")
        return root


def load(text: str, file: str) -> tuple[Any, list[tuple[Mark, str]]]:
    """Parse one YAML document; returns (value, duplicate-key problems).

    Raises:
        YamlSyntaxError: on malformed YAML, with the position of the problem.
    """
    b = _Builder(text, file)
    gc_was_on = gc.isenabled()
    gc.disable()  # thousands of small containers, no cycles: collection passes are pure cost here
    try:
        return b.document(), b.duplicates
    except yaml.MarkedYAMLError as e:
        m = e.problem_mark or e.context_mark
        mark = Mark(file, m.line + 1, m.column + 1) if m else Mark(file, 1, 1)
        msg = " ".join(p for p in (e.context, e.problem) if p)
        raise YamlSyntaxError(mark, f"YAML syntax: {msg}") from None
    except yaml.YAMLError as e:
        raise YamlSyntaxError(Mark(file, 1, 1), f"YAML: {e}") from None
    finally:
        b.parser.dispose()
        if gc_was_on:
            gc.enable()
