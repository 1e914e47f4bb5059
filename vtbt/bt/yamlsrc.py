"""YAML with positions: safe loading (libyaml when present) that remembers where each value was.

Tree validation must point at the line that is wrong, so the loader keeps a mark for every
mapping key, mapping value and list item. Only the YAML safe schema is accepted: no Python tags.
"""

from __future__ import annotations

from dataclasses import dataclass

import yaml
from yaml.constructor import SafeConstructor

try:  # libyaml is ~10x faster and gives the same marks
    from yaml import CSafeLoader as _Loader
except ImportError:  # pragma: no cover - PyYAML without libyaml
    from yaml import SafeLoader as _Loader  # type: ignore[assignment]


@dataclass(frozen=True, slots=True)
class Mark:
    """1-based position in a file."""

    file: str
    line: int
    column: int


class LMap(dict):
    """A mapping that knows where it, each key and each value stand in the file."""

    __slots__ = ("mark", "key_marks", "value_marks")

    def kmark(self, key: str) -> Mark:
        return self.key_marks.get(key, self.mark)

    def vmark(self, key: str) -> Mark:
        return self.value_marks.get(key, self.mark)


class LList(list):
    """A sequence that knows where it and each item stand in the file."""

    __slots__ = ("mark", "item_marks")

    def imark(self, i: int) -> Mark:
        return self.item_marks[i] if i < len(self.item_marks) else self.mark


class YamlSyntaxError(Exception):
    def __init__(self, mark: Mark, message: str):
        self.mark, self.message = mark, message
        super().__init__(message)


_STR = "tag:yaml.org,2002:str"
_INT = "tag:yaml.org,2002:int"
_FLOAT = "tag:yaml.org,2002:float"
_BOOL = "tag:yaml.org,2002:bool"
_NULL = "tag:yaml.org,2002:null"
_MAP = "tag:yaml.org,2002:map"
_SEQ = "tag:yaml.org,2002:seq"
_SAFE_SCALAR_TAGS = {_STR, _INT, _FLOAT, _BOOL, _NULL}


class _Builder:
    def __init__(self, file: str):
        self.file = file
        self.constructor = SafeConstructor()
        self.duplicates: list[tuple[Mark, str]] = []

    def mark(self, node: yaml.Node) -> Mark:
        """Where the node's content starts (after the opening quote of a quoted scalar)."""
        m = node.start_mark
        quoted = isinstance(node, yaml.ScalarNode) and node.style in ("'", '"')
        return Mark(self.file, m.line + 1, m.column + 1 + quoted)

    def scalar(self, node: yaml.ScalarNode):
        tag, v = node.tag, node.value
        if tag == _STR:
            return v
        if tag == _NULL:
            return None
        if tag == _BOOL:
            return v.lower() in ("true", "yes", "on")
        if tag == _INT:
            try:
                return int(v)
            except ValueError:
                return self.constructor.construct_yaml_int(node)
        if tag == _FLOAT:
            try:
                return float(v)
            except ValueError:
                return self.constructor.construct_yaml_float(node)
        if tag not in _SAFE_SCALAR_TAGS:
            raise YamlSyntaxError(self.mark(node), f"YAML tag {tag!r} is not allowed (safe schema only)")
        return self.constructor.construct_object(node)  # pragma: no cover

    def build(self, node: yaml.Node):
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node)
        if isinstance(node, yaml.SequenceNode):
            if node.tag != _SEQ:
                raise YamlSyntaxError(self.mark(node), f"YAML tag {node.tag!r} is not allowed")
            out = LList(self.build(n) for n in node.value)
            out.mark = self.mark(node)
            out.item_marks = [self.mark(n) for n in node.value]
            return out
        if isinstance(node, yaml.MappingNode):
            if node.tag != _MAP:
                raise YamlSyntaxError(self.mark(node), f"YAML tag {node.tag!r} is not allowed")
            out = LMap()
            out.mark = self.mark(node)
            out.key_marks, out.value_marks = {}, {}
            for knode, vnode in node.value:
                if not isinstance(knode, yaml.ScalarNode):
                    raise YamlSyntaxError(self.mark(knode), "mapping keys must be plain scalars")
                key = self.scalar(knode)
                if knode.tag == "tag:yaml.org,2002:merge":
                    raise YamlSyntaxError(self.mark(knode), "YAML merge keys ('<<') are not supported")
                key = str(key) if not isinstance(key, str) else key
                if key in out:
                    self.duplicates.append((self.mark(knode), f"duplicate key {key!r} (first at line {out.key_marks[key].line})"))
                    continue
                out[key] = self.build(vnode)
                out.key_marks[key] = self.mark(knode)
                out.value_marks[key] = self.mark(vnode)
            return out
        raise YamlSyntaxError(self.mark(node), "unsupported YAML node")  # pragma: no cover


def load(text: str, file: str) -> tuple[object, list[tuple[Mark, str]]]:
    """Parse one YAML document; returns (value, duplicate-key problems).

    Raises:
        YamlSyntaxError: on malformed YAML, with the position of the problem.
    """
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as e:
        m = e.problem_mark or e.context_mark
        mark = Mark(file, m.line + 1, m.column + 1) if m else Mark(file, 1, 1)
        msg = " ".join(p for p in (e.context, e.problem) if p)
        raise YamlSyntaxError(mark, f"YAML syntax: {msg}") from None
    except yaml.YAMLError as e:
        raise YamlSyntaxError(Mark(file, 1, 1), f"YAML: {e}") from None
    if node is None:
        return None, []
    b = _Builder(file)
    return b.build(node), b.duplicates
