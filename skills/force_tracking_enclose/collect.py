"""``vtbt collect tshirt-demo`` and ``vtbt collect tshirt-field``: the demonstration and the
dataset D of the T-shirt paper (Sec. IV-A), made on the trained (medium) shirt.

Both run a behaviour tree on the hanging station: find the edge by touch (Algorithm 1), grasp,
then walk the taught path (demo) or sweep the 1 cm grid (D). The demonstration is kept only if,
after release, the shirt hangs on both hanger arms - the paper replays its taught trajectory "to
ensure it is desirable" too. Outputs are ``.npz`` files written atomically, with the command line,
the setup and the seed inside.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import shlex
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable

import numpy as np

from vtbt.commands import register_command
from vtbt.errors import VtbtError

from .demo import SHEAR_SOURCES, shear_unit

STATION = "robots/tshirt_hanging/setup.yaml"
TREE = "trees/hang_tshirt.yaml"
TOOL = [0.0, 90.0, 0.0]
GRASPED = "find_and_grasp"  # the tree's step that ends with the shirt held
WATCH = "still_pinched"  # the tree's watch on the grasp lock beside its walk: a walk of D stops where it fails


def task_tree() -> dict[str, Any]:
    """The hanging task tree (``TREE``) as a document, found from any working folder."""
    import yaml

    from .demo import resolve

    return yaml.safe_load(resolve(TREE).read_text())


def _grasp_part(search_z: float | None, search_dz: float = 0.0) -> tuple[dict[str, Any], list[dict[str, Any]],
                                                                         dict[str, Any]]:
    """The hanging tree's own first steps, up to the felt grasp (``find_and_grasp``; its blackboard
    and tick rate too: the cloth is chaotic enough that another tick rate gives another grasp), so
    that the demonstration and D start from the grasp the task itself makes; ``search_z`` moves
    the search line (and the ready pose) to another height, ``search_dz`` by that much (as the bench
    moves it)."""
    doc = task_tree()
    steps = doc["root"]["sequence"]
    names = [st.get("name") for st in steps]
    if GRASPED not in names:
        raise VtbtError(f"{TREE}: no top-level step named '{GRASPED}' to collect after")
    bb = dict(doc.get("blackboard", {}))
    if search_z is not None:
        bb = search_line_moved(bb, lambda z: float(search_z))
    if search_dz:
        bb = search_line_raised(bb, search_dz)
    tick = {"tick_hz": doc["tick_hz"]} if "tick_hz" in doc else {}
    return bb, steps[: names.index(GRASPED) + 1], tick


def skill_node(node: Any, name: str) -> dict | None:
    """The skill node called ``name`` in a tree document, or the one skill a decorator called
    ``name`` wraps (``search`` is a timeout around the search skill)."""
    if isinstance(node, list):
        return next((hit for c in node if (hit := skill_node(c, name)) is not None), None)
    if not isinstance(node, dict):
        return None
    if node.get("name") == name:
        while "skill" not in node:
            kids = [v for v in node.values() if isinstance(v, dict)]
            if len(kids) != 1:
                return None
            node = kids[0]
        return node
    return next((hit for c in node.values() if (hit := skill_node(c, name)) is not None), None)


def walk_node(doc: dict) -> dict:
    """The tree's enclosing motion: the skill node named ``walk``."""
    walk = skill_node(doc["root"], "walk")
    if walk is None:
        raise VtbtError(f"{TREE}: no skill node named 'walk' (the enclosing motion)")
    return walk


def skill_nodes(node: Any, skill: str) -> list[dict]:
    """Every node of a tree document that runs ``skill``, in document order."""
    if isinstance(node, dict):
        own = [node] if node.get("skill") == skill else []
        return own + [w for c in node.values() for w in skill_nodes(c, skill)]
    if isinstance(node, list):
        return [w for c in node for w in skill_nodes(c, skill)]
    return []


def watch_node(doc: dict) -> dict:
    """The tree's watch beside its walk (``still_pinched``), its outputs left to the caller."""
    watch = skill_node(doc["root"], WATCH)
    if watch is None or watch.get("skill") != "cloth_held":
        raise VtbtError(f"{TREE}: no cloth_held node named '{WATCH}' (the watch on the pinch beside the walk)")
    return {k: v for k, v in watch.items() if k != "outputs"}


def walk_nodes(node: Any) -> list[dict]:
    """Every ``force_tracking_enclose`` node of a tree (the walk, and any walk again a tree adds)."""
    return skill_nodes(node, "force_tracking_enclose")


def walk_params(ns: argparse.Namespace) -> dict[str, Any]:
    """The task tree's walk params (below), the shear read as the command line asks."""
    walked = tree_walk_params()
    return walked if ns.shear_from is None else {**walked, "shear_from": ns.shear_from}


def tree_walk_params() -> dict[str, Any]:
    """What the demonstration and D take from the task tree's enclosing walk: its shear limit
    (``force_limit_px``, required: they are walked under the limit the task runs with), the
    plane it walks in (``plane_y``: the shirt reads other shear in another plane) and the shear it
    reads (``shear_from``: the tracker compares like with like), the last two defaulting as the skill's;
    and how closely it must settle at a waypoint, where the tree sets it (a held shirt that drags the
    arm 5 mm off one would abort a stricter demonstration the task walks through)."""
    from skills.common.motion import settling_params

    from .behaviour import ForceTrackingEnclose

    params = walk_node(task_tree()).get("params", {})
    if "force_limit_px" not in params:
        raise VtbtError(f"{TREE}: the enclosing walk has no force_limit_px param")
    p = ForceTrackingEnclose.filled_params(params)
    return {"force_limit_px": float(p["force_limit_px"]), "plane_y": float(p["plane_y"]),
            "shear_from": str(p["shear_from"]),
            **{k: float(params[k]) for k in settling_params() if k in params}}


SEARCH_LINE = ("ready", "search_left", "search_right", "wide_left", "wide_right")  # the tree's search-line poses


def search_line_moved(bb: dict[str, Any], height: Any) -> dict[str, Any]:
    """The tree's blackboard with each search-line pose (and the ready pose) at ``height(z)``."""
    return {**bb, **{k: [bb[k][0], bb[k][1], height(bb[k][2])] for k in SEARCH_LINE if k in bb}}


def search_line_raised(bb: dict[str, Any], dz: float) -> dict[str, Any]:
    """The search line moved up by ``dz`` (m; to 0.1 mm), as the bench jitters it and its forks repeat it."""
    return search_line_moved(bb, lambda z: round(z + dz, 4))


def run_tree(doc: dict[str, Any], robot: str, seed: int, max_time_s: float) -> tuple[int, dict[str, Any], str]:
    """Run the collection tree as ``vtbt run`` does (a skill package never drives a backend itself):
    (exit status, the tree's blackboard, what vtbt printed)."""
    import subprocess

    import yaml

    with tempfile.TemporaryDirectory(prefix="vtbt-collect-") as d:
        path, out = os.path.join(d, "collect.yaml"), os.path.join(d, "outputs.json")
        Path(path).write_text(yaml.safe_dump(doc, sort_keys=False))
        cmd = [sys.executable, "-m", "vtbt.cli", "run", path, "--robot", robot, "--seed", str(seed),
               "--max-time", str(max_time_s), "--outputs", out]
        p = subprocess.run(cmd, capture_output=True, text=True)
        bb = json.loads(Path(out).read_text()) if os.path.exists(out) else {}
        return p.returncode, bb, (p.stdout + p.stderr).strip()


def write_atomic(path: Path, write: Callable[[str], None]) -> None:
    """``write(tmp)`` fills a file beside ``path`` that then replaces it: never a half-written output."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=path.suffix)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _save(out: str, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
    buf = io.BytesIO()
    np.savez(buf, **arrays, meta=np.array(json.dumps(meta)))
    write_atomic(Path(out), lambda tmp: Path(tmp).write_bytes(buf.getvalue()))


def _common(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--robot", default=STATION, help="the hanging station setup (default: the medium shirt)")
    ap.add_argument("--shear-from", choices=SHEAR_SOURCES, default=None,
                    help="the shear read (force_tracking_enclose's shear_from; default: the task tree's walk's)")
    ap.add_argument("--seed", type=int, default=8, help="the episode (default 8: the one the shipped data come from)")
    ap.add_argument("--search-z", type=float, default=None, help="height of the grasp search line (m; default: the tree's)")


@register_command("collect", "tshirt-demo", "the demonstration: walk a taught path on the trained shirt, keep it if it hangs the shirt")
def collect_demo(argv: list[str]) -> int:
    from .demo import load_path

    ap = argparse.ArgumentParser(prog="vtbt collect tshirt-demo")
    _common(ap)
    ap.add_argument("--path", default="robots/tshirt_hanging/demo_path.yaml", help="the taught path (YAML)")
    ap.add_argument("--out", default="skills/force_tracking_enclose/data/demo_medium.npz")
    ns = ap.parse_args(argv)
    X_d = load_path(ns.path)
    walked = walk_params(ns)
    bb0, steps, tick = _grasp_part(ns.search_z)
    steps = steps + [
        {"skill": "force_tracking_enclose", "name": "walk_taught_path",
         "params": {"method": "fixed", "demo": ns.path, **walked, "rpy_deg": TOOL, "timeout_s": 400.0},
         "inputs": {"x_grasp": "{x_grasp}"},
         "outputs": {"forces": "{forces}", "trajectory": "{trajectory}", "x_end": "{x_end}"}},
        {"skill": "open_gripper", "name": "release"},
        {"skill": "move_to_pose", "name": "draw_fingers_out", "params": {"linear": True, "speed_m_s": 0.05},
         "inputs": {"position": "{x_end}", "rpy_deg": TOOL, "offset": [-0.08, 0.0, 0.0]}},
        {"skill": "wait", "name": "settle", "params": {"duration_s": 2.0}},
        {"skill": "verify_hanging", "name": "hangs"},
    ]
    rc, bb, said = run_tree({"tree": "collect_tshirt_demo", **tick, "blackboard": bb0, "root": {"sequence": steps}},
                        ns.robot, ns.seed, 700.0)
    if rc != 0:
        print(f"vtbt collect tshirt-demo: the taught path did not hang the shirt; nothing written\n{said}",
              file=sys.stderr)
        return 1
    F_d = np.asarray(bb["forces"], float)
    meta = {"command": "vtbt collect tshirt-demo " + shlex.join(argv), "robot": ns.robot, "seed": ns.seed, "walk": walked,
            "x_grasp": list(map(float, bb["x_grasp"]))}
    _save(ns.out, {"X_d": X_d, "F_d": F_d}, meta)
    print(f"{ns.out}: {len(X_d)} waypoints, peak shear {np.linalg.norm(F_d, axis=1).max():.2f} {shear_unit(walked['shear_from'])}, shirt hung")
    return 0


DEMO = "skills/force_tracking_enclose/data/demo_medium.npz"
CROSS = "0.03,0 -0.03,0 0,0.03 0,-0.03"


def _shifts(text: str) -> list[tuple[float, float]]:
    try:
        out = [tuple(float(v) for v in item.split(",")) for item in text.split()]
    except ValueError:
        out = []
    if not out or any(len(o) != 2 for o in out):
        raise VtbtError(f"--shifts: expected space-separated dx,dz pairs in metres (e.g. '{CROSS}'), got {text!r}")
    return out  # type: ignore[return-value]


@register_command("collect", "tshirt-field", "dataset D: shear on a grid of positions left of the grasp, on the trained shirt")
def collect_field(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(
        prog="vtbt collect tshirt-field",
        description="Dataset D. 'shifts' (default): walk the demonstration's path shifted by each (dx, dz), one "
                    "fresh episode each, and record the shear at every waypoint - positions reached the way the "
                    "tracker reaches them. 'grid': one serpentine sweep of a grid (the cloth's history then differs "
                    "from the task's: measured at the grasp point, the demonstration read 0.4 px there, the sweep, "
                    "arriving after its first row, 5.1 px).")
    _common(ap)
    ap.add_argument("--pattern", choices=("shifts", "grid"), default="shifts")
    ap.add_argument("--demo", default=DEMO, help="shifts: the demonstration whose path is walked")
    ap.add_argument("--shifts", default=CROSS, help="shifts: the (dx, dz) offsets, m")
    ap.add_argument("--no-demo", action="store_true",
                    help="shifts: leave out the demonstration's own samples (by default they are D's zero shift: "
                         "the same shirt, episode and grasp)")
    ap.add_argument("--jobs", type=int, default=2, help="shifts: walks simulated at once")
    ap.add_argument("--step", type=float, default=0.01, help="grid spacing (m; the paper: 1 cm)")
    ap.add_argument("--left", type=float, default=0.34, help="grid: how far left the grid may reach (m)")
    ap.add_argument("--top-z", type=float, default=0.63, help="grid: upper boundary, the hanger's bottom (m)")
    ap.add_argument("--clear-x", type=float, default=0.48, help="grid: left of this x (past the free tip) rows rise higher (m)")
    ap.add_argument("--free-top-z", type=float, default=0.77, help="grid: upper boundary past the tip (m)")
    ap.add_argument("--out", default="skills/force_tracking_enclose/data/field_medium_D.npz")
    ns = ap.parse_args(argv)
    walked = walk_params(ns)
    meta = {"command": "vtbt collect tshirt-field " + shlex.join(argv), "robot": ns.robot, "seed": ns.seed, "walk": walked,
            "pattern": ns.pattern}
    if ns.pattern == "shifts":
        X, F, walks = _along_shifted_demo(ns, walked)
        meta["walks"] = walks
        meta["x_grasp"] = next(w["x_grasp"] for w in walks if "x_grasp" in w)
    else:
        X, F, meta["x_grasp"] = _grid_sweep(ns, walked)
    _save(ns.out, {"X": X, "F": F}, meta)
    print(f"{ns.out}: {len(X)} points, shear up to {np.linalg.norm(F, axis=1).max():.2f} {shear_unit(walked['shear_from'])}")
    return 0


def _along_shifted_demo(ns: argparse.Namespace, walked: dict[str, Any]) -> tuple[np.ndarray, np.ndarray, list[dict[str, Any]]]:
    """One episode per shift (the same seed: the same grasp), the path walked with the fixed method
    until its end or the pad's limit - a walk stopped at the limit keeps the points it measured,
    as the paper's region ends where the shear reaches the sensor's limit - or until the shirt slips
    out of the pinch (the task tree's own watch on the grasp lock): an empty pinch reads ~0 px,
    and D once held 26 such readings past x = -0.30 m, from which N_o learned that drawing the collar
    further out releases its pull, and Eq. 4 shifted stiffer shirts' paths outwards into the limit."""
    from concurrent.futures import ThreadPoolExecutor

    from .demo import read_demo, shear_source

    shifts = _shifts(ns.shifts)
    X_d, F_d, made = read_demo(ns.demo)  # fail now, not after the first walk
    if not ns.no_demo:  # its samples stand for the zero shift only if it was made the same way
        if (made.get("seed"), made.get("robot")) != (ns.seed, ns.robot) or ns.search_z is not None:
            raise VtbtError(f"{ns.demo} was made with seed {made.get('seed')} on {made.get('robot')}; this D is for "
                            f"seed {ns.seed} on {ns.robot}{' at another search height' if ns.search_z is not None else ''}"
                            " - pass --no-demo (and a zero shift in --shifts) or a matching demonstration")
    if not ns.no_demo and made.get("walk", walked)["plane_y"] != walked["plane_y"]:
        raise VtbtError(f"{ns.demo} was walked in the plane y = {made['walk']['plane_y']:g} m; {TREE} walks in "
                        f"y = {walked['plane_y']:g} m - remake the demonstration (vtbt collect tshirt-demo) or pass --no-demo")
    if not ns.no_demo and shear_source(made) != walked["shear_from"]:
        raise VtbtError(f"{ns.demo} read its shear from {shear_source(made)}; {TREE} reads shear_from "
                        f"{walked['shear_from']} - remake the demonstration (vtbt collect tshirt-demo) or pass --no-demo")
    bb0, steps, tick = _grasp_part(ns.search_z)
    watch = {**watch_node(task_tree()), "outputs": {"slipped": "{slipped}"}}

    def walk(shift: tuple[float, float]) -> dict[str, Any]:
        tree = steps + [
            {"name": "walk_or_stop", "fallback": [
                {"name": "walk_while_held", "parallel": [
                    {"skill": "force_tracking_enclose", "name": "walk_shifted",
                     "params": {"method": "fixed", "demo": ns.demo, "offset_m": list(shift), **walked,
                                "rpy_deg": TOOL, "timeout_s": 400.0},
                     "inputs": {"x_grasp": "{x_grasp}"},
                     "outputs": {"forces": "{forces}", "trajectory": "{trajectory}"}},
                    watch],
                 "success": "one"},
                {"skill": "log", "name": "stopped",
                 "params": {"message": "walk stopped (limit, blocked or slipped)"}}]},
            {"skill": "open_gripper", "name": "release"},
        ]
        rc, bb, said = run_tree({"tree": "collect_tshirt_field", **tick, "blackboard": bb0,
                                 "root": {"sequence": tree}}, ns.robot, ns.seed, 700.0)
        if rc != 0 or "x_grasp" not in bb:
            raise VtbtError(f"walk shifted by {shift}: the tree failed; nothing written\n{said}")
        return bb

    with ThreadPoolExecutor(max_workers=max(1, ns.jobs)) as pool:
        results = list(pool.map(walk, shifts))
    X, F, walks = [], [], []
    if not ns.no_demo:
        g_demo = np.asarray(made.get("x_grasp", [np.nan] * 3), float)
        g_walk = np.asarray(results[0]["x_grasp"], float)
        if not np.allclose(g_demo, g_walk, atol=0.002):  # the same seed gave another grasp: another episode
            print(f"  the walks grasped at {g_walk.round(3).tolist()}, the demonstration at {g_demo.round(3).tolist()}: "
                  "its samples are left out", file=sys.stderr)
            ns.no_demo = True
    if not ns.no_demo:
        X.append(X_d)
        F.append(F_d)
        walks.append({"shift_m": [0.0, 0.0], "points": len(X_d), "from": ns.demo,
                      "peak_px": float(np.linalg.norm(F_d, axis=1).max())})
    for shift, bb in zip(shifts, results):
        g = np.asarray(bb["x_grasp"], float)[[0, 2]]
        T = np.asarray(bb.get("trajectory", []), float).reshape(-1, 2)
        Fw = np.asarray(bb.get("forces", []), float).reshape(-1, 2)
        n = min(len(T), len(Fw))
        slipped = bool(bb.get("slipped", False))
        if slipped:  # the walk read on while the watch's grace ran: its last reading may be of an empty pinch
            n = max(0, n - 1)
        X.append(T[:n] - g)
        F.append(Fw[:n])
        walks.append({"shift_m": list(shift), "points": n, "x_grasp": list(map(float, bb["x_grasp"])),
                      "peak_px": float(np.linalg.norm(Fw[:n], axis=1).max()) if n else 0.0, "slipped": slipped})
        print(f"  shift {shift}: {n} points, peak {walks[-1]['peak_px']:.2f} {shear_unit(walked['shear_from'])}, grasp x {bb['x_grasp'][0]:.3f}"
              + (" (the shirt slipped out of the pinch: the walk stopped there)" if slipped else ""))
    return np.concatenate(X), np.concatenate(F), walks


def _grid_sweep(ns: argparse.Namespace, walked: dict[str, Any]) -> tuple[np.ndarray, np.ndarray, list[float]]:
    bb0, steps, tick = _grasp_part(ns.search_z)
    steps = steps + [
        {"skill": "tactile_field_scan", "name": "sweep_grid",
         "params": {"step_m": ns.step, "left_m": ns.left, "below_m": 0.02, "top_z_m": ns.top_z, "rpy_deg": TOOL,
                    "clear_x_m": ns.clear_x, "free_top_z_m": ns.free_top_z, "timeout_s": 3400.0,
                    **walked},  # rows end at stop_px; a jump past the task's limit ends the sweep
         "inputs": {"x_grasp": "{x_grasp}"}, "outputs": {"X": "{X}", "F": "{F}"}},
        {"skill": "open_gripper", "name": "release"},
    ]
    rc, bb, said = run_tree({"tree": "collect_tshirt_field", **tick, "blackboard": bb0, "root": {"sequence": steps}},
                        ns.robot, ns.seed, 3600.0)
    if rc != 0:
        raise VtbtError(f"the sweep did not finish; nothing written\n{said}")
    return np.asarray(bb["X"], float), np.asarray(bb["F"], float), list(map(float, bb["x_grasp"]))
