"""YAML task trees -> validated plan -> py_trees tree.

Loading happens in three passes so that nothing moves before everything is checked:

1. *parse* each file (once per file): YAML syntax, node kinds, fields, params, port names;
2. *wire* the tree, expanding ``include:`` with a scoped blackboard per instance: every port is
   bound to a full blackboard key (``/scope/key``) or a literal, includes are resolved and cycle
   checked, and every key's writers and readers are type-checked against each other;
3. *build* the py_trees behaviours (only when there were no errors).

All problems of all files are collected and raised together as a :class:`TreeLoadError`; each
names file:line:column and the node path.

A tree file::

    tree: pick_block              # name of the tree (its root path in logs)
    tick_hz: 50                   # default tick rate (robot clock)
    ports:                        # only for trees used by other trees
      inputs:  {target: {type: pose, doc: where to place}}
      outputs: {grasped: bool}
    blackboard: {attempts: 0}     # initial values (this tree's scope)
    root:
      sequence:
        - skill: move_to_pose
          inputs: {pose: "{target}"}
        - include: subtrees/grasp.yaml
          name: grasp
          outputs: {grasped: "{grasped}"}
"""

from __future__ import annotations

import difflib
import gc
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import Diagnostic, TreeLoadError
from .. import yamlsrc
from . import nodes
from .expr import Expr, ExprError, compile_expr
from .ports import Literal, Param, Port, parse_ref
from .registry import get_skill
from .skill import _STORAGE, BoundExpr, RunContext, Skill
from .types import compatible, get_type, known_types
from ..yamlsrc import LList, LMap, Mark

COMPOSITES = {
    "sequence": ("sequence", True),
    "reactive_sequence": ("sequence", False),
    "fallback": ("fallback", True),
    "selector": ("fallback", True),
    "reactive_fallback": ("fallback", False),
    "reactive_selector": ("fallback", False),
    "parallel": ("parallel", None),
}
# decorator kind -> {option: (Param, )}
DECORATORS: dict[str, dict[str, Param]] = {
    "retry": {"attempts": Param("int", doc="tries before FAILURE", range=(1, None))},
    "repeat": {"times": Param("int", doc="successes needed; -1 repeats forever", range=(-1, None))},
    "timeout": {"seconds": Param("float", doc="robot-clock seconds before FAILURE", range=(0, None))},
    "rate_limit": {"hz": Param("float", doc="most child ticks per robot-clock second", range=(1e-6, None))},
    "inverter": {},
    "force_success": {},
    "force_failure": {},
    "run_once": {},
}
LEAVES = ("skill", "condition", "set", "include")
KINDS = tuple(COMPOSITES) + tuple(DECORATORS) + LEAVES
_KINDS = frozenset(KINDS)
_COMMON = {"name"}
_FIELDS: dict[str, set[str]] = {
    **{k: _COMMON for k in COMPOSITES},
    "parallel": _COMMON | {"success", "synchronise"},
    **{k: _COMMON | set(v) for k, v in DECORATORS.items()},
    "skill": _COMMON | {"params", "inputs", "outputs"},
    "include": _COMMON | {"inputs", "outputs"},
    "condition": _COMMON,
    "set": _COMMON,
}
_TOP = {"tree", "description", "tick_hz", "robot", "ports", "blackboard", "root"}
_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")
_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def _suggest(word: str, options: Any) -> str:
    close = difflib.get_close_matches(str(word), list(options), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


# ----------------------------------------------------------------------------- parsed files
@dataclass
class RawNode:
    kind: str
    name: str
    explicit_name: bool
    mark: Mark
    children: list["RawNode"] = field(default_factory=list)
    opts: dict[str, Any] = field(default_factory=dict)
    skill: type[Skill] | None = None
    params: dict[str, Any] = field(default_factory=dict)
    inputs: dict[str, tuple[Any, Mark]] = field(default_factory=dict)  # port -> (ref key | Literal, mark)
    outputs: dict[str, tuple[str, Mark]] = field(default_factory=dict)
    include: str = ""  # absolute path of the included file
    expr: Expr | None = None
    expr_mark: Mark | None = None
    values: dict[str, tuple[Any, Mark]] = field(default_factory=dict)  # set: key -> value
    expr_params: dict[str, Mark] = field(default_factory=dict)  # params of type expr -> position


@dataclass
class TreeFile:
    path: str  # as shown to the user
    name: str = ""
    description: str = ""
    tick_hz: float | None = None
    robot: str | None = None
    inputs: dict[str, Port] = field(default_factory=dict)
    outputs: dict[str, Port] = field(default_factory=dict)
    port_marks: dict[str, Mark] = field(default_factory=dict)
    blackboard: dict[str, tuple[Any, Mark]] = field(default_factory=dict)
    root: RawNode | None = None
    ok: bool = True
    node_count: int = 0


# ----------------------------------------------------------------------------- wired plan
@dataclass
class Planned:
    raw: RawNode
    path: str
    children: list["Planned"] = field(default_factory=list)
    inputs: dict[str, Any] = field(default_factory=dict)  # port -> full key | Literal
    outputs: dict[str, str] = field(default_factory=dict)
    refs: dict[str, Any] = field(default_factory=dict)  # condition ref -> full key | Literal
    values: dict[str, Any] = field(default_factory=dict)  # set: full key -> value
    param_refs: dict[str, dict[str, Any]] = field(default_factory=dict)  # expr param -> ref -> full key
    file: str = ""


@dataclass
class _Use:
    type: str | None  # None: a literal written by set:/blackboard:, checked by value
    value: Any
    mark: Mark
    node: str
    what: str


@dataclass
class _Scope:
    ns: str  # "" at the root, "/grasp" inside an include named grasp
    remap: dict[str, tuple[Any, str, Mark]]  # declared port -> (full key | Literal, declared type, decl mark)

    def resolve(self, key: str) -> Any:
        hit = self.remap.get(key)
        if hit is not None:
            return hit[0]
        return f"{self.ns}/{key}"


class LoadedTree:
    """A validated tree: its plan, initial blackboard and what the runner needs to build it."""

    def __init__(self, file: TreeFile, plan: Planned, initial: dict[str, Any], node_count: int):
        self.file = file
        self.plan = plan
        self.initial = initial
        self.node_count = node_count

    @property
    def name(self) -> str:
        return self.file.name

    @property
    def tick_hz(self) -> float | None:
        return self.file.tick_hz

    def build(self, ctx: RunContext | None = None, seed_blackboard: bool = True) -> Any:
        """Make the py_trees behaviours; ``ctx`` is shared by every node (clock, robot).

        With ``seed_blackboard`` the trees' ``blackboard:`` values are written to py_trees'
        blackboard, so the result can be ticked by plain py_trees too.
        """
        ctx = ctx or RunContext()
        if seed_blackboard:
            _STORAGE.update(self.initial)
        return _build(self.plan, ctx)


class Loader:
    """Loads and validates tree files. One Loader caches each parsed file."""

    def __init__(self, provided: set[str] | None = None):
        self.files: dict[str, TreeFile] = {}
        self.diags: list[Diagnostic] = []
        self.provided = {k if k.startswith("/") else "/" + k for k in (provided or set())}

    # -- helpers ------------------------------------------------------------------------------
    def err(self, mark: Any, msg: str, node: str = "") -> None:
        mark = _res(mark)
        self.diags.append(Diagnostic(mark.file, mark.line, mark.column, msg, node))

    # -- pass 1: parse -------------------------------------------------------------------------
    def parse_file(self, path: str, shown: str | None = None) -> TreeFile:
        abspath = os.path.abspath(path)
        if abspath in self.files:
            return self.files[abspath]
        shown = shown or _display(abspath)
        tf = TreeFile(path=shown)
        self.files[abspath] = tf
        n0 = len(self.diags)
        try:
            text = Path(abspath).read_text(encoding="utf-8")
        except FileNotFoundError:
            self.err(Mark(shown, 1, 1), "file not found")
            tf.ok = False
            return tf
        except (OSError, UnicodeDecodeError) as e:
            self.err(Mark(shown, 1, 1), f"cannot read: {e}")
            tf.ok = False
            return tf
        try:
            doc, dups = yamlsrc.load(text, shown)
        except yamlsrc.YamlSyntaxError as e:
            self.err(e.mark, e.message)
            tf.ok = False
            return tf
        for mark, msg in dups:
            self.err(mark, msg)
        self._parse_top(doc, tf, abspath)
        tf.ok = len(self.diags) == n0
        return tf

    def _parse_top(self, doc: Any, tf: TreeFile, abspath: str) -> None:
        top = Mark(tf.path, 1, 1)
        if not isinstance(doc, LMap):
            self.err(getattr(doc, "mark", top), "a tree file is a mapping with 'tree:' and 'root:'")
            return
        for k in doc:
            if k not in _TOP:
                self.err(doc.kmark(k), f"unknown top-level field '{k}'{_suggest(k, _TOP)}")
        name = doc.get("tree")
        if name is None:
            self.err(doc.mark, "missing 'tree: NAME' (the tree's name)")
            name = Path(abspath).stem
        elif not isinstance(name, str) or not _NAME.match(name):
            self.err(doc.vmark("tree"), f"tree name must be a word (letters, digits, _ . -), got {name!r}")
            name = Path(abspath).stem
        tf.name = name
        tf.description = str(doc.get("description", ""))
        if "tick_hz" in doc:
            hz = doc["tick_hz"]
            if isinstance(hz, bool) or not isinstance(hz, (int, float)) or hz <= 0:
                self.err(doc.vmark("tick_hz"), f"tick_hz must be a number > 0, got {hz!r}")
            else:
                tf.tick_hz = float(hz)
        if "robot" in doc:
            tf.robot = str(doc["robot"])
        if "ports" in doc:
            self._parse_ports(doc["ports"], doc.vmark("ports"), tf)
        bb = doc.get("blackboard")
        if bb is not None:
            if not isinstance(bb, LMap):
                self.err(doc.vmark("blackboard"), "blackboard: is a mapping of key: initial value")
            else:
                for k, v in bb.items():
                    if not _KEY.match(k):
                        self.err(bb.kmark(k), f"blackboard key {k!r} must be a word (letters, digits, _)")
                    tf.blackboard[k] = (v, bb.vmark(k))
        if "root" not in doc:
            self.err(doc.mark, "missing 'root:' (the tree's top node)")
            return
        names: dict[str, Mark] = {}
        tf.root = self._parse_node(doc["root"], doc.vmark("root"), tf, abspath, names, name)

    def _parse_ports(self, ports: Any, mark: Mark, tf: TreeFile) -> None:
        if not isinstance(ports, LMap):
            self.err(mark, "ports: is a mapping with 'inputs:' and/or 'outputs:'")
            return
        for direction in ports:
            if direction not in ("inputs", "outputs"):
                self.err(ports.kmark(direction), f"ports: has 'inputs' and 'outputs', not '{direction}'")
                continue
            decls = ports[direction]
            if not isinstance(decls, LMap):
                self.err(ports.vmark(direction), f"ports.{direction} is a mapping of port name: type")
                continue
            target = tf.inputs if direction == "inputs" else tf.outputs
            for pname, spec in decls.items():
                pm = decls.kmark(pname)
                if not _KEY.match(pname):
                    self.err(pm, f"port name {pname!r} must be a word (letters, digits, _)")
                    continue
                if pname in tf.inputs or pname in tf.outputs:
                    self.err(pm, f"port '{pname}' is declared twice")
                    continue
                if isinstance(spec, str):
                    spec_map: dict[str, Any] = {"type": spec}
                    smark = decls.vmark(pname)
                elif isinstance(spec, LMap):
                    spec_map, smark = dict(spec), spec.mark
                    for f in spec:
                        if f not in ("type", "doc", "default"):
                            self.err(spec.kmark(f), f"port field '{f}' unknown; use type, doc, default")
                else:
                    self.err(decls.vmark(pname), f"port '{pname}': give a type name or {{type:, doc:, default:}}")
                    continue
                tname = spec_map.get("type", "any")
                try:
                    get_type(tname)
                except KeyError:
                    self.err(smark, f"port '{pname}': unknown type {tname!r}{_suggest(tname, known_types())}")
                    continue
                default = spec_map.get("default", Port.__dataclass_fields__["default"].default)
                if direction == "outputs" and "default" in spec_map:
                    self.err(smark, f"output port '{pname}' cannot have a default")
                port = Port(tname, str(spec_map.get("doc", "")), default)
                if not port.required and not get_type(tname).check(default):
                    self.err(smark, f"port '{pname}': default {default!r} is not a {tname}")
                target[pname] = port
                tf.port_marks[pname] = pm

    def _parse_node(self, v: Any, mark: Mark, tf: TreeFile, abspath: str, names: dict[str, Mark], parent: str) -> RawNode | None:
        tf.node_count += 1
        if isinstance(v, str) and v in _KINDS:
            self.err(mark, f"'{v}' needs a value: write '{v}: ...'", parent)
            return None
        if not isinstance(v, LMap):
            self.err(getattr(v, "mark", mark), f"a node is a mapping with one of: {', '.join(KINDS)}", parent)
            return None
        kinds = [k for k in v if k in _KINDS]
        if not kinds:
            unknown = next((k for k in v if k not in _COMMON), None)
            hint = _suggest(unknown, KINDS) if unknown else ""
            self.err(v.mark, f"unknown node type '{unknown}'{hint}; a node is one of: {', '.join(KINDS)}" if unknown
                     else "node has no type (sequence, skill, condition, ...)", parent)
            return None
        if len(kinds) > 1:
            self.err(v.kmark(kinds[1]), f"one node per mapping: found both '{kinds[0]}' and '{kinds[1]}' "
                     "(put them in a sequence list)", parent)
            return None
        kind = kinds[0]
        nmark = (v, kind, "k")  # positions are resolved only if an error needs them
        raw_name = v.get("name")
        explicit = raw_name is not None
        if explicit and (not isinstance(raw_name, str) or not _NAME.match(raw_name)):
            self.err(v.vmark("name"), f"node name must be a word (letters, digits, _ . -), got {raw_name!r}", parent)
            raw_name, explicit = None, False
        default_name = kind
        if kind == "skill" and isinstance(v[kind], str):
            default_name = v[kind]
        elif kind == "include" and isinstance(v[kind], str):
            default_name = Path(v[kind]).stem
        name = raw_name if explicit else default_name
        path = f"{parent}/{name}"
        if explicit:
            if name in names:
                self.err(v.vmark("name"), f"duplicate node name '{name}' (also at line {names[name].line})", path)
            else:
                names[name] = v.vmark("name")
        for k in v:
            if k != kind and k not in _FIELDS[kind]:
                self.err(v.kmark(k), f"unknown field '{k}' for {kind}{_suggest(k, _FIELDS[kind] - {'name'})}", path)
        node = RawNode(kind=kind, name=name, explicit_name=explicit, mark=nmark)
        body, bmark = v[kind], (v, kind, "v")

        if kind in COMPOSITES:
            if not isinstance(body, LList):
                self.err(bmark, f"{kind}: takes a list of child nodes", path)
                return node
            if not body:
                self.err(bmark, f"{kind} has no children", path)
            for i, c in enumerate(body):
                child = self._parse_node(c, body.imark(i), tf, abspath, names, path)
                if child is not None:
                    node.children.append(child)
            if kind == "parallel":
                success = v.get("success", "all")
                if success not in ("all", "one"):
                    self.err(v.vmark("success"), f"parallel success: is 'all' or 'one', got {success!r}", path)
                sync = v.get("synchronise", True)
                if not isinstance(sync, bool):
                    self.err(v.vmark("synchronise"), f"synchronise: is true or false, got {sync!r}", path)
                node.opts = {"success": success, "synchronise": bool(sync)}
        elif kind in DECORATORS:
            for opt, spec in DECORATORS[kind].items():
                if opt not in v:
                    self.err(nmark, f"{kind} needs '{opt}:' ({spec.doc})", path)
                    continue
                problem = spec.problem(v[opt])
                if problem:
                    self.err(v.vmark(opt), f"{kind} {opt}: {problem}", path)
                else:
                    node.opts[opt] = v[opt]
            if kind == "timeout" and node.opts.get("seconds", 1) == 0:
                self.err(v.vmark("seconds"), "timeout seconds: must be > 0", path)
            if isinstance(body, LList):
                self.err(bmark, f"{kind} decorates one child node; wrap several in a sequence", path)
            else:
                child = self._parse_node(body, bmark, tf, abspath, names, path)
                if child is not None:
                    node.children.append(child)
        elif kind == "condition":
            if not isinstance(body, str):
                self.err(bmark, f"condition: takes an expression string, e.g. \"{{force_n}} < 5\", got {body!r}", path)
            else:
                try:
                    node.expr = compile_expr(body)
                    node.expr_mark = bmark
                except ExprError as e:
                    self.err(_offset(_res(bmark), body, e.offset), f"condition: {e.message}", path)
        elif kind == "set":
            if not isinstance(body, LMap) or not body:
                self.err(bmark, "set: takes a mapping of key: value, e.g. set: {attempts: 0}", path)
            else:
                for k, val in body.items():
                    key = parse_ref(k) or k
                    if not _KEY.match(key):
                        self.err(body.kmark(k), f"set: key {k!r} must be a word (letters, digits, _)", path)
                    node.values[key] = (val, body.vmark(k))
        elif kind == "skill":
            self._parse_skill(node, v, body, bmark, path)
        elif kind == "include":
            self._parse_include(node, v, body, bmark, path, abspath)
        return node

    def _parse_skill(self, node: RawNode, v: LMap, body: Any, bmark: Mark, path: str) -> None:
        if not isinstance(body, str):
            self.err(bmark, f"skill: takes a registered skill name, got {body!r}", path)
            return
        cls = get_skill(body)
        if cls is None:
            tree = _find_tree_skill(body, v.file)
            if tree is not None:  # a tree used as a skill
                node.kind = "include"
                node.include = tree
                self._parse_ports_use(node, v, path, None)
                if "params" in v:
                    self.err(v.kmark("params"), "a tree used as a skill takes inputs:, not params:", path)
                return
            from .registry import all_skills

            self.err(bmark, f"unknown skill '{body}'{_suggest(body, all_skills())} (see 'vtbt skills')", path)
            return
        node.skill = cls
        params = v.get("params") or yamlsrc.new_map(v.file)
        if not isinstance(params, LMap):
            self.err(v.vmark("params"), "params: is a mapping of name: value", path)
            params = yamlsrc.new_map(v.file)
        for pname, val in params.items():
            spec = cls.params.get(pname)
            if spec is None:
                known = ", ".join(cls.params) or "none"
                self.err(params.kmark(pname), f"skill '{body}' has no param '{pname}'{_suggest(pname, cls.params)}"
                         f" (params: {known})", path)
                continue
            if isinstance(val, str) and parse_ref(val):
                self.err(params.vmark(pname), f"param '{pname}' is fixed at load time; blackboard values go "
                         "through inputs:", path)
                continue
            problem = spec.problem(val)
            if problem:
                self.err(params.vmark(pname), f"param '{pname}' {problem}", path)
            elif spec.type == "expr":
                try:
                    node.params[pname] = compile_expr(val)
                    node.expr_params[pname] = params.vmark(pname)
                except ExprError as e:
                    self.err(_offset(params.vmark(pname), val, e.offset), f"param '{pname}': {e.message}", path)
            else:
                node.params[pname] = val
        missing = False
        for pname, spec in cls.params.items():
            if spec.required and pname not in params:
                missing = True
                self.err(v.kmark("skill"), f"skill '{body}' needs param '{pname}' ({spec.describe()}; {spec.doc})", path)
        if not missing and len(node.params) == len(params):  # each value valid: check them together
            for pname, problem in cls.params_problems(cls.filled_params(node.params)):
                mark = params.vmark(pname) if pname in params else v.kmark("skill")
                self.err(mark, f"param '{pname}' {problem}", path)
        self._parse_ports_use(node, v, path, cls)

    def _parse_ports_use(self, node: RawNode, v: LMap, path: str, cls: type[Skill] | None) -> None:
        """Read inputs:/outputs: of a skill or include node (names checked later for includes)."""
        for direction in ("inputs", "outputs"):
            m = v.get(direction)
            if m is None:
                continue
            if not isinstance(m, LMap):
                self.err(v.vmark(direction), f"{direction}: is a mapping of port: \"{{key}}\"", path)
                continue
            for port, val in m.items():
                if cls is not None:
                    declared = cls.inputs if direction == "inputs" else cls.outputs
                    other = cls.outputs if direction == "inputs" else cls.inputs
                    if port not in declared:
                        if port in other:
                            where = "outputs" if direction == "inputs" else "inputs"
                            self.err(m.kmark(port), f"'{port}' is an {where[:-1]} port of '{cls.skill_name}'; "
                                     f"put it under {where}:", path)
                        else:
                            names = ", ".join(declared) or "none"
                            self.err(m.kmark(port), f"skill '{cls.skill_name}' has no {direction[:-1]} port "
                                     f"'{port}'{_suggest(port, declared)} ({direction}: {names})", path)
                        continue
                ref = parse_ref(val)
                if direction == "outputs":
                    if ref is None:
                        self.err(m.vmark(port), f"output '{port}' must name a blackboard key like \"{{{port}}}\", "
                                 f"got {val!r}", path)
                        continue
                    node.outputs[port] = (ref, (m, port, "v"))
                else:
                    if isinstance(val, str) and "{" in val and ref is None:
                        self.err(m.vmark(port), f"input '{port}': {val!r} is not a key reference; write "
                                 "\"{key}\" (letters, digits, _ and / only)", path)
                        continue
                    if ref is None and cls is not None:
                        t = get_type(cls.inputs[port].type)
                        if not t.check(val):
                            self.err(m.vmark(port), f"input '{port}' expects {t.name} ({t.doc}), got {val!r}", path)
                            continue
                    node.inputs[port] = (ref if ref is not None else Literal(val), (m, port, "v"))
        if cls is not None:
            for port, spec in cls.inputs.items():
                if spec.required and port not in node.inputs and port not in (v.get("inputs") or {}):
                    self.err(node.mark, f"required input '{port}' ({spec.type}) of '{cls.skill_name}' is not wired; "
                             f"add inputs: {{{port}: \"{{{port}}}\"}}", path)

    def _parse_include(self, node: RawNode, v: LMap, body: Any, bmark: Mark, path: str, abspath: str) -> None:
        if not isinstance(body, str):
            self.err(bmark, f"include: takes a path to a tree file, got {body!r}", path)
            return
        target = os.path.normpath(os.path.join(os.path.dirname(abspath), body))
        if not os.path.isfile(target):
            self.err(bmark, f"include '{body}' not found (looked for {_display(target)})", path)
            return
        node.include = target
        self._parse_ports_use(node, v, path, None)

    # -- pass 2: wire --------------------------------------------------------------------------
    def wire(self, root_path: str) -> LoadedTree | None:
        """Parse ``root_path`` and its includes and bind every port; problems go to ``diags``."""
        gc_was_on = gc.isenabled()
        gc.disable()  # a tree is thousands of small acyclic objects: collector passes are pure cost
        try:
            return self._wire(root_path)
        finally:
            if gc_was_on:
                gc.enable()

    def _wire(self, root_path: str) -> LoadedTree | None:
        tf = self.parse_file(root_path)
        if tf.root is None:
            return None
        self.writes: dict[str, list[_Use]] = {}
        self.reads: dict[str, list[_Use]] = {}
        self.initial: dict[str, Any] = {}
        self.count = 0
        self.include_marks: list[tuple[Mark, str]] = []  # the include node that entered each stack level
        declared = {**tf.inputs, **tf.outputs}  # a root tree's ports keep their names and declared types
        scope = _Scope("", {k: (f"/{k}", p.type, tf.port_marks[k]) for k, p in declared.items()})
        for k, port in tf.inputs.items():  # the root tree's inputs come from the caller
            if not port.required:
                self.initial[f"/{k}"] = port.default
            self._write(f"/{k}", _Use(port.type, None, tf.port_marks[k], tf.name, f"tree input '{k}'"))
        self._seed_blackboard(tf, scope)
        plan = self._wire_node(tf.root, tf, scope, tf.name, [os.path.abspath(root_path)])
        self._check_keys()
        return LoadedTree(tf, plan, self.initial, self.count)

    def _seed_blackboard(self, tf: TreeFile, scope: _Scope) -> None:
        for k, (val, mark) in tf.blackboard.items():
            key = scope.resolve(k)
            if isinstance(key, Literal):
                self.err(mark, f"blackboard key '{k}' is an input port bound to a constant; it cannot be set here")
                continue
            self.initial[key] = val
            self._write(key, _Use(None, val, mark, tf.name, "blackboard: initial value"))

    def _write(self, key: str, use: _Use) -> None:
        self.writes.setdefault(key, []).append(use)

    def _read(self, key: str, use: _Use) -> None:
        self.reads.setdefault(key, []).append(use)

    def _declared_check(self, scope: _Scope, key: str, t: str, mark: Mark, path: str, reading: bool) -> None:
        hit = scope.remap.get(key)
        if hit is None or t == "any":
            return
        _, declared, dmark = hit
        ok = compatible(declared, t) if reading else compatible(t, declared)
        if not ok:
            verb = "reads" if reading else "writes"
            self.err(mark, f"{verb} {{{key}}} as {t}, but the tree declares port '{key}' as {declared} "
                     f"(line {dmark.line})", path)

    def _wire_node(self, raw: RawNode, tf: TreeFile, scope: _Scope, parent: str, stack: list[str]) -> Planned:
        self.count += 1
        path = f"{parent}/{raw.name}"
        p = Planned(raw=raw, path=path, file=tf.path)
        if raw.kind == "include":
            return self._wire_include(raw, p, scope, stack)
        for port, (b, mark) in raw.inputs.items():
            ptype = raw.skill.inputs[port].type if raw.skill else "any"
            if isinstance(b, Literal):
                p.inputs[port] = b
                continue
            full = scope.resolve(b)
            p.inputs[port] = full
            self._declared_check(scope, b, ptype, mark, path, reading=True)
            if isinstance(full, Literal):
                t = get_type(ptype)
                if not t.check(full.value):
                    self.err(mark, f"input '{port}' ({ptype}) reads {{{b}}}, bound to {full.value!r} which is not a "
                             f"{ptype}", path)
            else:
                self._read(full, _Use(ptype, None, mark, path, f"input '{port}' of '{raw.skill.skill_name}'"))
        for port, (b, mark) in raw.outputs.items():
            ptype = raw.skill.outputs[port].type
            full = scope.resolve(b)
            if isinstance(full, Literal):
                self.err(mark, f"output '{port}' writes {{{b}}}, an input port of this tree bound to a constant", path)
                continue
            p.outputs[port] = full
            self._declared_check(scope, b, ptype, mark, path, reading=False)
            self._write(full, _Use(ptype, None, mark, path, f"output '{port}' of '{raw.skill.skill_name}'"))
        if raw.expr is not None:
            for ref, off in raw.expr.keys:
                full = scope.resolve(ref)
                p.refs[ref] = full
                if not isinstance(full, Literal):
                    self._read(full, _Use("any", None, _offset(_res(raw.expr_mark), raw.expr.source, off), path,
                                          f"condition '{raw.expr.source}'"))
        for pname, pmark in raw.expr_params.items():
            expr = raw.params[pname]
            refs = p.param_refs[pname] = {}
            for ref, off in expr.keys:
                full = refs[ref] = scope.resolve(ref)
                if not isinstance(full, Literal):
                    self._read(full, _Use("any", None, _offset(pmark, expr.source, off), path,
                                          f"param '{pname}' ('{expr.source}')"))
        for key, (val, mark) in raw.values.items():
            full = scope.resolve(key)
            if isinstance(full, Literal):
                self.err(mark, f"set: {{{key}}} is an input port bound to a constant", path)
                continue
            p.values[full] = val
            self._write(full, _Use(None, val, mark, path, "set:"))
        seen: dict[str, int] = {}
        for c in raw.children:
            child = self._wire_node(c, tf, scope, path, stack)
            n = seen.get(c.name, 0) + 1
            seen[c.name] = n
            if n > 1:  # auto-named siblings: keep paths unique
                child_name = f"{c.name}_{n}"
                child.path = f"{path}/{child_name}"
                _repath(child, child.path)
            p.children.append(child)
        return p

    def _wire_include(self, raw: RawNode, p: Planned, scope: _Scope, stack: list[str]) -> Planned:
        path = p.path
        if not raw.include:  # the include itself was already reported (not found, bad value)
            return p
        if raw.include in stack:
            i = stack.index(raw.include)
            chain = " -> ".join(_display(s) for s in stack[i:] + [raw.include])
            # report it where the cycle is entered: the include in the first file of the loop
            mark, where = self.include_marks[i] if i < len(self.include_marks) else (raw.mark, path)
            self.err(mark, f"include cycle: {chain}", where)
            return p
        sub = self.parse_file(raw.include)
        if sub.root is None or not sub.ok:
            if sub.ok:
                self.err(raw.mark, f"included tree {sub.path} has no root", path)
            return p
        remap: dict[str, tuple[Any, str, Mark]] = {}
        inner_ns = f"{scope.ns}/{raw.name}"
        v_inputs = {k: val for k, val in raw.inputs.items()}
        for port, (b, mark) in v_inputs.items():
            decl = sub.inputs.get(port)
            if decl is None:
                where = " (it is an output)" if port in sub.outputs else ""
                self.err(mark, f"tree '{sub.name}' has no input port '{port}'{where}{_suggest(port, sub.inputs)} "
                         f"(inputs: {', '.join(sub.inputs) or 'none'})", path)
                continue
            if isinstance(b, Literal):
                if not get_type(decl.type).check(b.value):
                    self.err(mark, f"input '{port}' of tree '{sub.name}' is {decl.type}, got {b.value!r}", path)
                remap[port] = (b, decl.type, sub.port_marks[port])
                continue
            full = scope.resolve(b)
            self._declared_check(scope, b, decl.type, mark, path, reading=True)
            if not isinstance(full, Literal):
                self._read(full, _Use(decl.type, None, mark, path, f"input '{port}' of tree '{sub.name}'"))
            remap[port] = (full, decl.type, sub.port_marks[port])
        for port, decl in sub.inputs.items():
            if port in remap:
                continue
            if decl.required:
                self.err(raw.mark, f"required input '{port}' ({decl.type}) of tree '{sub.name}' is not wired", path)
                placeholder = f"{inner_ns}/{port}"  # reported once here, not again at every reader inside
                self._write(placeholder, _Use(decl.type, None, raw.mark, path, f"input '{port}' (unwired)"))
                remap[port] = (placeholder, decl.type, sub.port_marks[port])
            else:
                remap[port] = (Literal(decl.default), decl.type, sub.port_marks[port])
        for port, (b, mark) in raw.outputs.items():
            decl = sub.outputs.get(port)
            if decl is None:
                where = " (it is an input)" if port in sub.inputs else ""
                self.err(mark, f"tree '{sub.name}' has no output port '{port}'{where}{_suggest(port, sub.outputs)} "
                         f"(outputs: {', '.join(sub.outputs) or 'none'})", path)
                continue
            full = scope.resolve(b)
            if isinstance(full, Literal):
                self.err(mark, f"output '{port}' writes {{{b}}}, an input port bound to a constant", path)
                continue
            self._declared_check(scope, b, decl.type, mark, path, reading=False)
            self._write(full, _Use(decl.type, None, mark, path, f"output '{port}' of tree '{sub.name}'"))
            remap[port] = (full, decl.type, sub.port_marks[port])
        for port, decl in sub.outputs.items():  # unwired outputs stay private but keep their declared type
            remap.setdefault(port, (f"{inner_ns}/{port}", decl.type, sub.port_marks[port]))
        inner = _Scope(inner_ns, remap)
        self._seed_blackboard(sub, inner)
        self.include_marks.append((raw.mark, path))
        child = self._wire_node(sub.root, sub, inner, path, stack + [raw.include])
        self.include_marks.pop()
        p.children.append(child)
        p.file = sub.path
        return p

    def _check_keys(self) -> None:
        for key, readers in self.reads.items():
            writers = self.writes.get(key)
            if not writers:
                if key in self.provided:
                    continue
                for r in readers:
                    self.err(r.mark, f"{r.what} reads {{{key.rsplit('/', 1)[-1]}}} (blackboard {key}) but nothing "
                             "writes it: no output, set:, blackboard: entry or tree input", r.node)
                continue
            for r in readers:
                for w in writers:
                    if w.type is None:
                        if r.type not in (None, "any") and not get_type(r.type).check(w.value):
                            self.err(r.mark, f"{r.what} reads {key} as {r.type}, but {w.what} at line {_res(w.mark).line} "
                                     f"sets it to {w.value!r}", r.node)
                    elif r.type is not None and not compatible(w.type, r.type):
                        wm = _res(w.mark)
                        self.err(r.mark, f"port type clash on {key}: {r.what} reads {r.type}, but {w.what} "
                                 f"({wm.file}:{wm.line}) writes {w.type}", r.node)
        for key, writers in self.writes.items():
            typed = [w for w in writers if w.type not in (None, "any")]
            for w in typed[1:]:
                if not (compatible(w.type, typed[0].type) or compatible(typed[0].type, w.type)):
                    first = _res(typed[0].mark)
                    self.err(w.mark, f"port type clash on {key}: {w.what} writes {w.type}, but {typed[0].what} "
                             f"({first.file}:{first.line}) writes {typed[0].type}", w.node)


def _res(mark: Any) -> Mark:
    """A position: given as a Mark, or lazily as (mapping, key, "k" | "v")."""
    if mark.__class__ is tuple:
        src, key, which = mark
        return src.kmark(key) if which == "k" else src.vmark(key)
    return mark


def _repath(p: Planned, path: str) -> None:
    for c in p.children:
        c.path = f"{path}/{c.path.rsplit('/', 1)[-1]}"
        _repath(c, c.path)


def _offset(mark: Mark | None, source: str, offset: int) -> Mark:
    """Position of character ``offset`` of a one-line scalar that starts at ``mark``."""
    if mark is None:
        return Mark("?", 1, 1)
    return Mark(mark.file, mark.line, mark.column + offset)


def _display(path: str) -> str:
    try:
        rel = os.path.relpath(path)
    except ValueError:  # pragma: no cover - other drive on Windows
        return path
    return rel if not rel.startswith("..") else path


def _find_tree_skill(name: str, from_file: str) -> str | None:
    """A tree file whose ``tree:`` is ``name``, beside the using file or under ./trees."""
    dirs = [os.path.dirname(os.path.abspath(from_file)), os.path.abspath("trees")]
    pat = re.compile(rf"^tree:\s*['\"]?{re.escape(name)}['\"]?\s*(#.*)?$", re.M)
    for d in dict.fromkeys(dirs):
        if not os.path.isdir(d):
            continue
        for root, _, files in os.walk(d):
            for f in sorted(files):
                if f.endswith((".yaml", ".yml")):
                    full = os.path.join(root, f)
                    if full == os.path.abspath(from_file):
                        continue
                    try:
                        head = Path(full).read_text(encoding="utf-8")[:4000]
                    except (OSError, UnicodeDecodeError):
                        continue
                    if pat.search(head) and re.search(r"^ports:", head, re.M):
                        return full
    return None


# ----------------------------------------------------------------------------- pass 3: build
def _build(p: Planned, ctx: RunContext) -> Any:
    raw = p.raw
    kids = [_build(c, ctx) for c in p.children]
    name = p.path.rsplit("/", 1)[-1]
    k = raw.kind
    if k in COMPOSITES:
        family, memory = COMPOSITES[k]
        if family == "sequence":
            node = nodes.make_sequence(name, kids, memory)
        elif family == "fallback":
            node = nodes.make_fallback(name, kids, memory)
        else:
            node = nodes.make_parallel(name, kids, raw.opts["success"], raw.opts["synchronise"])
    elif k == "retry":
        node = nodes.Retry(name=name, child=kids[0], num_failures=raw.opts["attempts"])
    elif k == "repeat":
        node = nodes.Repeat(name=name, child=kids[0], num_success=raw.opts["times"])
    elif k == "timeout":
        node = nodes.Timeout(name, kids[0], float(raw.opts["seconds"]), ctx)
    elif k == "rate_limit":
        node = nodes.RateLimit(name, kids[0], float(raw.opts["hz"]), ctx)
    elif k == "inverter":
        node = nodes.Inverter(name=name, child=kids[0])
    elif k == "force_success":
        node = nodes.ForceSuccess(name=name, child=kids[0])
    elif k == "force_failure":
        node = nodes.ForceFailure(name=name, child=kids[0])
    elif k == "run_once":
        node = nodes.make_run_once(name, kids[0])
    elif k == "condition":
        node = nodes.Condition(name, raw.expr, p.refs)
    elif k == "set":
        node = nodes.SetValues(name, p.values)
    elif k == "include":
        node = nodes.Subtree(name, kids[0], p.file)
    else:  # skill
        params = dict(raw.params)
        for pname, refs in p.param_refs.items():
            params[pname] = BoundExpr(raw.params[pname], refs)
        node = raw.skill(name=name, params=params, inputs=p.inputs, outputs=p.outputs, ctx=ctx)
    node._vt_path = p.path
    return node


def load_tree(path: str, provided: set[str] | None = None) -> LoadedTree:
    """Parse and validate ``path`` and everything it includes; raise every problem at once.

    Args:
        path: the tree file.
        provided: blackboard keys the caller will set before the first tick (test inputs).
    """
    loader = Loader(provided)
    tree = loader.wire(path)
    if loader.diags or tree is None:
        if not loader.diags:  # pragma: no cover - a file without a root always reports why
            loader.err(Mark(_display(path), 1, 1), "no tree")
        raise TreeLoadError(loader.diags)
    return tree


def validate_files(paths: list[str]) -> list[Diagnostic]:
    """Every problem in every given tree file (each file validated on its own)."""
    out: list[Diagnostic] = []
    for path in paths:
        loader = Loader()
        loader.wire(path)
        out.extend(loader.diags)
    return sorted(set(out), key=lambda d: (d.file, d.line, d.column, d.message))
