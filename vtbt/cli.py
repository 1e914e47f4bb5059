"""The ``vtbt`` command. Every error is one clear message and a non-zero exit, never a traceback.

Exit status: 0 success, 1 tree FAILURE (run) or problems found (validate), 2 bad input,
3 run halted (Ctrl-C, SIGTERM, time limit), 4 a skill raised (run) or an internal error.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

from .errors import TreeLoadError, VtbtError


def _tree_files(args: list[str]) -> list[str]:
    out: list[str] = []
    for a in args:
        p = Path(a)
        if p.is_dir():
            out.extend(sorted(str(f) for f in p.rglob("*.y*ml") if f.suffix in (".yaml", ".yml")))
        elif p.exists():
            out.append(a)
        else:
            raise VtbtError(f"{a}: no such file or directory")
    if not out:
        raise VtbtError(f"no tree files in {' '.join(args)}")
    return out


def cmd_validate(ns: argparse.Namespace) -> int:
    from .bt.loader import validate_files

    files = _tree_files(ns.trees)
    diags = validate_files(files)
    for d in diags:
        print(d)
    bad = len({d.file for d in diags})
    print(f"{len(files)} file(s) checked: {len(files) - bad} ok, {bad} with {len(diags)} error(s)",
          file=sys.stderr if diags else sys.stdout)
    return 1 if diags else 0


def cmd_show(ns: argparse.Namespace) -> int:
    from .bt.loader import load_tree
    from .bt.render import render

    tree = load_tree(ns.tree)
    text = render(tree, ns.format, ns.output)
    if text is not None:
        if ns.output:
            _atomic_write(ns.output, text)
        else:
            sys.stdout.write(text)
    else:
        print(f"wrote {ns.output or tree.name + '.' + ns.format}")
    return 0


def _atomic_write(path: str, text: str) -> None:
    tmp = f"{path}.tmp-{os.getpid()}"
    Path(tmp).write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _parse_sets(items: list[str]) -> dict[str, Any]:
    import yaml

    out = {}
    for it in items:
        if "=" not in it:
            raise VtbtError(f"--set {it!r}: write NAME=VALUE")
        k, v = it.split("=", 1)
        try:
            out[k.strip()] = yaml.safe_load(v) if v.strip() else ""
        except yaml.YAMLError as e:
            raise VtbtError(f"--set {it!r}: value is not a YAML scalar/list: {e}") from None
    return out


def cmd_run(ns: argparse.Namespace) -> int:
    from .backends.base import make_backend
    from .bt.loader import load_tree
    from .runtime.runner import run

    sets = _parse_sets(ns.set or [])
    tree = load_tree(ns.tree, provided=set(sets))
    opts: dict[str, Any] = {"scene": ns.scene} if ns.scene else {}
    if ns.recording:
        opts["recording"] = ns.recording
    robot = ns.robot or tree.file.robot
    if robot and ns.backend != "replay":
        opts["robot"] = robot
    backend = make_backend(ns.backend, **opts)
    log_dir = ns.record or _fresh_log_dir(os.path.join("runs", f"{tree.name}-{time.strftime('%Y%m%d-%H%M%S')}"))
    res = run(tree, backend, rate_hz=ns.rate, max_time_s=ns.max_time, seed=ns.seed, log_dir=log_dir, blackboard=sets,
              record=bool(ns.record))
    line = f"{res.status}: '{tree.name}' after {res.ticks} ticks, {res.sim_s:.3f} s robot time ({res.wall_s:.2f} s wall)"
    if res.failed_node:
        line += f"\n  failed: {res.failed_node}: {res.reason}"
    elif res.reason:
        line += f" ({res.reason})"
    print(line)
    print(f"  log: {res.log_path}  (vtbt log {os.path.dirname(res.log_path)})")
    if ns.outputs:
        _write_outputs(ns.outputs, res.outputs)
    return res.exit_code


def _fresh_log_dir(base: str) -> str:
    """``base``, or ``base-2``, ``base-3``...: the first that this process creates itself, so two runs
    started in the same second (a benchmark's parallel jobs) never share one event log."""
    os.makedirs(os.path.dirname(base) or ".", exist_ok=True)
    for k in range(1, 1000):
        path = base if k == 1 else f"{base}-{k}"
        try:
            os.mkdir(path)
            return path
        except FileExistsError:
            continue
    raise VtbtError(f"{base}: no free run folder name")


def _write_outputs(path: str, outputs: dict[str, Any]) -> None:
    """The root scope's blackboard at the end of a run (what the tree wrote: a grasp pose, a force
    profile): JSON, with big arrays (camera frames) in an .npz beside it."""
    from .runtime.outputs import write_outputs

    write_outputs(path, outputs)


def cmd_log(ns: argparse.Namespace) -> int:
    from .runtime.runner import format_timeline, read_log

    format_timeline(read_log(ns.run))
    return 0


def cmd_show_sensors(ns: argparse.Namespace) -> int:
    from .runtime.contact_sheet import write_contact_sheet

    out = ns.output or os.path.join(ns.recording, "sensors.png")
    print(f"wrote {write_contact_sheet(ns.recording, out, ns.moments)}")
    return 0


def cmd_skills(ns: argparse.Namespace) -> int:
    from .bt.registry import all_skills, import_problems

    skills = all_skills()
    if ns.name:
        cls = skills.get(ns.name)
        trees = _tree_skills() if cls is None else {}
        if ns.name in trees:
            path, tf = trees[ns.name]
            print(f"tree {tf.name}  ({path})\n\n  {tf.description}\n")
            for title, ports in (("inputs", tf.inputs), ("outputs", tf.outputs)):
                print(f"{title}:" if ports else f"{title}: none")
                for k, p in ports.items():
                    extra = "" if title == "outputs" else ("required" if p.required else f"default {p.default!r}")
                    print(f"  {k:<20} {p.type:<10} {extra:<14} {p.doc}")
            return 0
        if cls is None:
            import difflib

            close = difflib.get_close_matches(ns.name, skills, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise VtbtError(f"unknown skill '{ns.name}'{hint}")
        print(_describe(cls))
        return 0
    width = max((len(n) for n in skills), default=4)
    for name, cls in skills.items():
        doc = (cls.__doc__ or "").strip().splitlines()[0] if cls.__doc__ else ""
        ins = ",".join(cls.inputs) or "-"
        outs = ",".join(cls.outputs) or "-"
        print(f"{name:<{width}}  in: {ins:<24} out: {outs:<20} {doc}")
    trees = _tree_skills()
    if trees:
        print("\ntrees usable as skills (skill: NAME, or include: FILE):")
        for name, (path, tf) in trees.items():
            ins = ",".join(tf.inputs) or "-"
            outs = ",".join(tf.outputs) or "-"
            print(f"{name:<{width}}  in: {ins:<24} out: {outs:<20} {path}")
    for mod, problem in import_problems().items():
        print(f"warning: skill module {mod} failed to import: {problem}", file=sys.stderr)
    return 0


def _tree_skills() -> dict[str, Any]:
    """Trees under ./trees that declare ports: the palette's tree entries."""
    from .bt.loader import Loader

    out: dict[str, Any] = {}
    if not os.path.isdir("trees"):
        return out
    for f in sorted(Path("trees").rglob("*.yaml")):
        head = f.read_text(encoding="utf-8", errors="replace")
        if "\nports:" not in "\n" + head:
            continue
        tf = Loader().parse_file(str(f))
        if tf.ok and (tf.inputs or tf.outputs):
            out[tf.name] = (str(f), tf)
    return out


def _describe(cls: Any) -> str:
    lines = [f"skill {cls.skill_name}  ({cls.__module__}.{cls.__qualname__})", ""]
    lines += ["  " + ln.strip() for ln in (cls.__doc__ or "").strip().splitlines()]
    lines.append("")
    lines.append("params:" if cls.params else "params: none")
    for k, p in cls.params.items():
        lines.append(f"  {k:<20} {p.describe():<40} {p.doc}")
    for title, ports in (("inputs", cls.inputs), ("outputs", cls.outputs)):
        lines.append(f"{title}:" if ports else f"{title}: none")
        for k, p in ports.items():
            req = "required" if title == "inputs" and p.required else ("optional" if title == "inputs" else "")
            lines.append(f"  {k:<20} {p.type:<10} {req:<9} {p.doc}")
    return "\n".join(lines)


def cmd_group(ns: argparse.Namespace) -> int:
    from .commands import commands, run_command

    if ns.name is None:
        for name, doc in commands(ns.cmd).items():
            print(f"{name:<16} {doc}")
        return 0
    return run_command(ns.cmd, ns.name, ns.args)


_BUILTIN_BENCH = {"tree": "behaviour-tree tick, load and monitoring costs",
                  "robot": "kinematics, control loop and real-time factor",
                  "senses": "tactile, camera and recording costs"}


def cmd_bench(ns: argparse.Namespace) -> int:
    from .commands import commands, run_command

    if ns.name is None:
        for name, doc in {**_BUILTIN_BENCH, **commands("bench")}.items():
            print(f"{name:<16} {doc}")
        return 0
    if ns.name == "tree":
        from .bench import tree as bench_tree

        return bench_tree.main(ns.args)
    if ns.name == "robot":
        from .bench import robot as bench_robot

        return bench_robot.main(ns.args)
    if ns.name == "senses":
        from .bench import senses as bench_senses

        return bench_senses.main(ns.args)
    return run_command("bench", ns.name, ns.args)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="vtbt", description="visual-tactile behaviour trees")
    sub = ap.add_subparsers(dest="cmd", required=True)

    p = sub.add_parser("validate", help="check tree files (or directories of them) without running anything")
    p.add_argument("trees", nargs="+")
    p.set_defaults(fn=cmd_validate)

    p = sub.add_parser("show", help="draw a tree: ascii, dot, svg or png")
    p.add_argument("tree")
    p.add_argument("--format", default="ascii", choices=["ascii", "dot", "svg", "png"])
    p.add_argument("-o", "--output", help="file to write (default: stdout for ascii/dot, TREE.svg/png)")
    p.set_defaults(fn=cmd_show)

    p = sub.add_parser("run", help="run a tree on a backend")
    p.add_argument("tree")
    p.add_argument("--backend", default="mujoco", help="mujoco (default), replay, mock or wall")
    p.add_argument("--robot", help="robot or setup under robots/ (default: the tree's 'robot:')")
    p.add_argument("--scene", help="MJCF scene for the mujoco backend (no robot)")
    p.add_argument("--recording", metavar="DIR", help="for --backend replay: a folder written by --record")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--rate", type=float, help="tick rate in Hz (default: the tree's tick_hz or 20)")
    p.add_argument("--max-time", type=float, help="halt after this many robot-clock seconds")
    p.add_argument("--record", metavar="DIR", help="record every sensor stream, robot state, command and the event "
                   "log here (without it: only the event log, in runs/TREE-TIME/)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="blackboard value before the first tick")
    p.add_argument("--outputs", metavar="FILE.json", help="write the tree's blackboard (root scope) here at the end")
    p.set_defaults(fn=cmd_run)

    p = sub.add_parser("log", help="print a run's event log as a timeline")
    p.add_argument("run", help="run directory or events.jsonl")
    p.set_defaults(fn=cmd_log)

    p = sub.add_parser("show-sensors", help="a PNG contact sheet of a recording's cameras, depth and tactile pads")
    p.add_argument("recording", help="a folder written by 'vtbt run --record DIR'")
    p.add_argument("-o", "--output", help="PNG to write (default DIR/sensors.png)")
    p.add_argument("--moments", type=int, default=4, help="rows: evenly spaced moments of the run")
    p.set_defaults(fn=cmd_show_sensors)

    p = sub.add_parser("skills", help="list registered skills, or show one")
    p.add_argument("name", nargs="?")
    p.set_defaults(fn=cmd_skills)

    for group, help_ in (("train", "training commands (no NAME: list them)"),
                         ("collect", "data-collection commands: demonstrations, datasets (no NAME: list them)"),
                         ("eval", "evaluation commands for trained models (no NAME: list them)")):
        p = sub.add_parser(group, help=help_)
        p.add_argument("name", nargs="?")
        p.add_argument("args", nargs=argparse.REMAINDER, help=f"the command's own options (vtbt {group} NAME --help)")
        p.set_defaults(fn=cmd_group)

    p = sub.add_parser("bench", help="benchmarks that print figures (no NAME: list them)")
    p.add_argument("name", nargs="?")
    p.add_argument("args", nargs=argparse.REMAINDER, help="the benchmark's own options (vtbt bench NAME --help)")
    p.set_defaults(fn=cmd_bench)
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    ns = ap.parse_args(argv)
    try:
        return ns.fn(ns)
    except TreeLoadError as e:
        for d in e.diagnostics:
            print(d, file=sys.stderr)
        print(f"{len(e.diagnostics)} error(s); nothing was run", file=sys.stderr)
        return 2
    except VtbtError as e:
        print(f"vtbt: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("vtbt: interrupted", file=sys.stderr)
        return 3
    except BrokenPipeError:
        return 0
    except Exception as e:  # noqa: BLE001 - never a bare traceback for users
        if os.environ.get("VTBT_DEBUG"):
            raise
        print(f"vtbt: internal error: {type(e).__name__}: {e} (set VTBT_DEBUG=1 for the traceback)", file=sys.stderr)
        return 4


if __name__ == "__main__":
    sys.exit(main())
