"""Draw a validated tree without a robot: ASCII for terminals, Graphviz DOT (and SVG/PNG via dot)."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile

from ..errors import VtbtError
from .loader import COMPOSITES, DECORATORS, LoadedTree, Planned

_GLYPH = {"sequence": "->", "reactive_sequence": "->*", "fallback": "?", "selector": "?", "reactive_fallback": "?*",
          "reactive_selector": "?*", "parallel": "=>"}


def _label(p: Planned) -> str:
    r = p.raw
    name = p.path.rsplit("/", 1)[-1]
    if r.kind in COMPOSITES:
        extra = f" success={r.opts['success']}" if r.kind == "parallel" else ""
        return f"[{_GLYPH[r.kind]}] {name} ({r.kind}{extra})"
    if r.kind in DECORATORS:
        opts = " ".join(f"{k}={v}" for k, v in r.opts.items())
        return f"<{r.kind}{' ' + opts if opts else ''}> {name}"
    if r.kind == "condition":
        return f"(?) {name}: {r.expr.source if r.expr else ''}"
    if r.kind == "set":
        return f"(=) {name}: " + ", ".join(f"{k.rsplit('/', 1)[-1]}={v!r}" for k, v in p.values.items())
    if r.kind == "include":
        return f"[subtree] {name} ({p.file})"
    ports = [f"{k}<-{_b(v)}" for k, v in p.inputs.items()] + [f"{k}->{v}" for k, v in p.outputs.items()]
    params = ", ".join(f"{k}={getattr(v, 'source', v)!r}" for k, v in r.params.items())
    return f"{name} [skill {r.skill.skill_name}]" + (f" {{{params}}}" if params else "") + (
        f"  {' '.join(ports)}" if ports else "")


def _b(v: object) -> str:
    return v if isinstance(v, str) else repr(getattr(v, "value", v))


def ascii_tree(tree: LoadedTree) -> str:
    lines = [f"{tree.name}"]

    def walk(p: Planned, prefix: str, last: bool) -> None:
        lines.append(prefix + ("`-- " if last else "|-- ") + _label(p))
        for i, c in enumerate(p.children):
            walk(c, prefix + ("    " if last else "|   "), i == len(p.children) - 1)

    walk(tree.plan, "", True)
    return "\n".join(lines) + "\n"


def dot_tree(tree: LoadedTree) -> str:
    out = [f'digraph "{tree.name}" {{', "  graph [fontname=Helvetica, ordering=out];",
           "  node [fontname=Helvetica, fontsize=11];"]
    ids: dict[int, str] = {}

    def walk(p: Planned) -> str:
        nid = f"n{len(ids)}"
        ids[id(p)] = nid
        r = p.raw
        shape = {"condition": "ellipse", "set": "note", "include": "folder"}.get(r.kind, "box")
        if r.kind in COMPOSITES:
            shape = "box, style=filled, fillcolor=lightgrey"
        elif r.kind in DECORATORS:
            shape = "octagon"
        label = _label(p).replace("\\", "\\\\").replace('"', '\\"')
        out.append(f'  {nid} [label="{label}", shape={shape}];')
        for c in p.children:
            cid = walk(c)
            out.append(f"  {nid} -> {cid};")
        return nid

    walk(tree.plan)
    out.append("}")
    return "\n".join(out) + "\n"


def render(tree: LoadedTree, fmt: str, output: str | None) -> str | None:
    """ascii/dot return text; svg/png need Graphviz's ``dot`` and write ``output`` atomically."""
    if fmt == "ascii":
        return ascii_tree(tree)
    dot = dot_tree(tree)
    if fmt == "dot":
        return dot
    if fmt not in ("svg", "png"):
        raise VtbtError(f"unknown format {fmt!r}: use ascii, dot, svg or png")
    exe = shutil.which("dot")
    if exe is None:
        raise VtbtError("svg/png need Graphviz's 'dot' program (Debian: apt-get install graphviz); "
                        "'--format dot' works without it")
    output = output or f"{tree.name}.{fmt}"
    fd, tmp = tempfile.mkstemp(prefix=".vtbt-", suffix=f".{fmt}", dir=os.path.dirname(os.path.abspath(output)))
    os.close(fd)
    try:
        proc = subprocess.run([exe, f"-T{fmt}", "-o", tmp], input=dot.encode(), capture_output=True, timeout=60)
        if proc.returncode != 0:
            raise VtbtError(f"dot failed: {proc.stderr.decode(errors='replace').strip()}")
        os.replace(tmp, output)  # never a half-written picture
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return None
