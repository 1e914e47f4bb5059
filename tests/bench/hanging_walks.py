"""Enclosing walks compared from the same grasp: the hanging tree up to its felt grasp, then one
forked copy of that moment per walk variant, each walking and releasing as the tree does.

    MUJOCO_GL=egl .venv/bin/python tests/bench/hanging_walks.py --seeds 0 5 --variants V.yaml

Why: everything before the walk is chaotic (a 1.2 s longer approach flips an outcome), so two
variants run as whole episodes differ in their grasps as much as in their walks. Forked from one
grasp, they differ only in the walk. ``V.yaml`` maps a variant's name to what it changes in the
tree's ``walk`` node's params, e.g.::

    shipped: {}
    fixed: {method: fixed}
    wider: {method: fixed, demo: my_path.yaml, plane_y: 0.0}

Each variant is walked, released, the fingers drawn out and the shirt left to settle (the tree's
own ``release``, ``draw_fingers_out``, ``let_it_settle`` and ``hangs_on_both_arms``); the tree's
watches beside the walk are left out. Printed: per seed the grasp, per variant the verdict, the
safety margin, the part of the free arm inside the shirt at the release and the peak shear; at the
end, per variant, how many of its walks hung and from which seeds.
``--trace`` also keeps the cloth's vertices and the tool every second (``s<seed>_<variant>.npz``, with the
shirt's name; ``collar_passage.py`` reads it) and
what of the robot touches the hanger then, with the normal force (``s<seed>_<variant>_contacts.json``).

``--rest`` runs the whole rest of the tree instead (its watches beside the walk and what it does
after them included), and a variant maps skill node names to the params it changes in them, e.g.::

    shipped: {}
    reach_further: {walk: {reach: 1.15}, release: {width_m: 0.05}}

Each grasp line also says what the pinch holds (layer, column, row of the nearest cloth vertex,
and the collar's end's distance); ``--grasp-only`` stops there.

``--bench-runs 2 3`` forks the grasps of ``vtbt bench hanging``'s runs 2 and 3 (each run's seed and
search line), so that a variant is compared on the bench's own jittered grasps.

A fork costs ~1.5 min of a core on the medium shirt, the grasp ~1.5 min once per seed.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

TAIL = ("release", "draw_fingers_out", "let_it_settle", "hangs_on_both_arms")


def load_variants(path: str | None, walk_params: set[str], rest: bool = False) -> dict[str, dict[str, Any]]:
    """Each variant's changes: walk params, or with ``rest`` skill node name -> its params."""
    import yaml

    import skills  # noqa: F401 - register the skills (their params are checked)
    from skills.force_tracking_enclose.collect import skill_node, task_tree
    from vtbt.bt.registry import get_skill
    from vtbt.errors import VtbtError

    if path is None:
        return {"shipped": {}, "fixed": {"walk": {"method": "fixed"}} if rest else {"method": "fixed"}}
    try:
        doc = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as e:
        raise VtbtError(f"{path}: cannot read the variants: {e}") from None
    if not isinstance(doc, dict) or not doc:
        raise VtbtError(f"{path}: expected a mapping of variant name -> walk params (e.g. 'fixed: {{method: fixed}}')")
    tree_root = task_tree()["root"] if rest else None  # read once: every variant's nodes are looked up in it
    for name, over in doc.items():
        if over is None:
            doc[name] = over = {}
        if not isinstance(over, dict):
            raise VtbtError(f"{path}: variant '{name}': expected a mapping of {'nodes' if rest else 'walk params'}, "
                            f"got {over!r}")
        if rest:
            for node_name, params in over.items():
                node = skill_node(tree_root, str(node_name))
                if node is None:
                    raise VtbtError(f"{path}: variant '{name}': the tree has no skill node named '{node_name}'")
                if not isinstance(params, dict):
                    raise VtbtError(f"{path}: variant '{name}', node '{node_name}': expected a mapping of params")
                unknown = sorted(set(params) - set(get_skill(node["skill"]).params))
                if unknown:
                    raise VtbtError(f"{path}: variant '{name}', node '{node_name}': {node['skill']} has no param "
                                    f"{', '.join(unknown)}")
            continue
        unknown = sorted(set(over) - walk_params)
        if unknown:
            raise VtbtError(f"{path}: variant '{name}': force_tracking_enclose has no param {', '.join(unknown)}")
    return {str(k): v for k, v in doc.items()}


def grasp_changes(items: list[str]) -> dict[str, dict[str, Any]]:
    """``NODE.PARAM=VALUE`` items -> node name -> params, each checked against the tree's steps up
    to the grasp and the node's skill."""
    import yaml

    import skills  # noqa: F401 - register the skills (their params are checked)
    from skills.force_tracking_enclose.collect import _grasp_part, skill_node
    from vtbt.bt.registry import get_skill
    from vtbt.errors import VtbtError

    steps = _grasp_part(None)[1]
    out: dict[str, dict[str, Any]] = {}
    for item in items:
        key, eq, text = item.partition("=")
        node_name, dot, param = key.partition(".")
        if not (eq and dot and node_name and param):
            raise VtbtError(f"--grasp-param {item!r}: expected NODE.PARAM=VALUE")
        node = skill_node(steps, node_name)
        if node is None:
            raise VtbtError(f"--grasp-param {item!r}: no skill node named '{node_name}' before the grasp")
        if param not in get_skill(node["skill"]).params:
            raise VtbtError(f"--grasp-param {item!r}: {node['skill']} has no param {param}")
        try:
            out.setdefault(node_name, {})[param] = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise VtbtError(f"--grasp-param {item!r}: the value is not YAML: {e}") from None
    return out


class Station:
    """The hanging tree's document and one backend, ticked by hand so that it can be forked."""

    def __init__(self, robot: str, search_z: float | None = None, trace: bool = False,
                 grasp_params: dict[str, dict[str, Any]] | None = None, search_dz: float = 0.0):
        import skills  # noqa: F401 - register the skills
        from skills.force_tracking_enclose.collect import _grasp_part, skill_node, task_tree
        from vtbt.backends.mujoco.backend import MujocoBackend

        # the tree's own first steps up to the felt grasp (and its blackboard, search line moved), as
        # the demonstration and D take them
        bb, self.grasp_steps, _ = _grasp_part(search_z, search_dz)
        for node_name, params in (grasp_params or {}).items():  # checked by grasp_changes()
            node = skill_node(self.grasp_steps, node_name)
            node["params"] = {**node.get("params", {}), **params}
        self.doc = {**task_tree(), "blackboard": bb}
        steps = self.doc["root"]["sequence"]
        names = [s.get("name") for s in steps]
        self.tail = [steps[names.index(n)] for n in TAIL]
        self.rest = steps[names.index(self.grasp_steps[-1]["name"]) + 1:]  # all the tree does after the grasp
        self.backend = MujocoBackend(robot=robot)
        self.tracing = trace
        self.trace: list[tuple[float, np.ndarray, np.ndarray]] = []
        self.touches: list[dict[str, Any]] = []  # per traced second: robot geom -> hanger geom, N

    def tree(self, children: list[dict[str, Any]]) -> Any:
        import yaml

        from vtbt.bt.loader import load_tree
        from vtbt.bt.skill import _STORAGE

        doc = {**copy.deepcopy(self.doc), "root": {"name": "bench", "sequence": copy.deepcopy(children)}}
        with tempfile.TemporaryDirectory(prefix="vtbt-walks-") as d:
            path = os.path.join(d, "tree.yaml")
            Path(path).write_text(yaml.safe_dump(doc, sort_keys=False))
            return load_tree(path, provided={k.lstrip("/") for k in _STORAGE})

    def lock(self) -> Any:
        """The gripper's cloth lock (None on a robot without one)."""
        from vtbt.errors import VtbtError
        from vtbt.robot.interfaces import ClothLock

        try:
            return self.backend.robot.part("cloth_lock", ClothLock)
        except VtbtError:  # a station without a lock has no slip to report
            return None

    def truth(self) -> Any:
        from vtbt.robot.interfaces import SceneTruth

        return self.backend.robot.part("truth", SceneTruth).read()

    def tick(self, tree: Any, limit_s: float) -> tuple[str, list[str]]:
        """Tick ``tree`` at the task's rate until it finishes or ``limit_s`` of robot time pass."""
        import py_trees
        from py_trees.common import Status

        from vtbt.bt.monitor import Monitor, attach
        from vtbt.bt.skill import _STORAGE, RunContext

        b = self.backend
        for k, v in tree.initial.items():
            _STORAGE.setdefault(k, v)
        root = tree.build(RunContext(clock=b.clock, robot=b.robot, log=lambda e: None), seed_blackboard=False)
        monitor = Monitor(None, b.clock.now_s)  # kept in memory: why each node failed, also inside a branch left behind
        attach(root, monitor)
        bt = py_trees.trees.BehaviourTree(root)
        bt.setup(timeout=30.0, robot=b.robot, clock=b.clock)
        period, t0 = 1.0 / float(self.doc.get("tick_hz", 50)), b.clock.now_s()
        lock, self.let_go = self.lock(), None
        held = lock is not None and lock.state().locked
        while True:
            bt.tick()
            monitor.flush()
            state = lock.state() if held else None
            if state is not None and not state.locked:  # the pinch let go: by the tree's hand, or the shirt slipped out
                held = False
                self.let_go = {"during": step_under_way(monitor.events()), "released": not state.slipped,
                               "tcp_xz": self.truth().points["tcp"][[0, 2]].round(3).tolist()}
            if root.status in (Status.SUCCESS, Status.FAILURE) or b.clock.now_s() - t0 > limit_s:
                break
            if self.tracing and (not self.trace or b.clock.now_s() - self.trace[-1][0] >= 1.0):
                t = self.truth()
                self.trace.append((b.clock.now_s(), t.vertices["shirt"].copy(), t.points["tcp"].copy()))
                self.touches.append({"t": round(b.clock.now_s(), 2), "tcp": t.points["tcp"].round(4).tolist(),
                                     "contacts": robot_on_hanger(b.model, b.data)})
            b.advance(period)
        return root.status.name, failures(monitor.events())


def robot_on_hanger(model: Any, data: Any) -> list[list[Any]]:
    """Each contact between a robot geom and a hanger geom now: [robot geom, hanger geom, normal N].
    Why: a walk held back short of its waypoint may be the fingers pressing on the hanger, which the
    pad does not feel."""
    import mujoco

    from vtbt.backends.mujoco.forces import contact_force_on

    name = lambda g: mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, int(g)) or f"geom{int(g)}"  # noqa: E731
    out = []
    for i in range(data.ncon):
        g = data.contact.geom[i]
        if (data.contact.flex[i] >= 0).any():  # the cloth's, as the pads tell it (sensors.py)
            continue
        a, b = name(g[0]), name(g[1])
        if a.startswith("hanger"):
            a, b = b, a
        if b.startswith("hanger") and not a.startswith("hanger"):
            out.append([a, b, round(contact_force_on(model, data, i, int(g[0]))[0], 2)])
    return out


def step_under_way(events: list[dict[str, Any]]) -> str:
    """The innermost node holding every node still running: a leaf in a sequence, the parallel of a
    walk and its watchers."""
    running: dict[str, bool] = {}
    for e in events:
        if "to" in e:
            running[e["node"]] = e["to"] == "RUNNING"
    live = [n.split("/") for n, r in running.items() if r]
    leaves = [p for p in live if not any(len(q) > len(p) and q[:len(p)] == p for q in live)]
    common = os.path.commonprefix(leaves)  # element-wise on the paths' parts
    return common[-1] if common else ""


def failures(events: list[dict[str, Any]]) -> list[str]:
    """Each failure that began at a node, in order, with its reason: also those inside a branch the
    tree left behind (a fallback's walk that hit the limit), whose status is gone by the end. A node
    that failed without saying why is named alone; one failing because a child did is left out."""
    return [e["node"].rsplit("/", 1)[-1] + (f" ({e['reason']})" if e.get("reason") else "") for e in events
            if e.get("to") == "FAILURE" and not e.get("reason", "").startswith("because ")]


def rest_with(st: Station, over: dict[str, dict[str, Any]]) -> list[dict[str, Any]]:
    """The tree's steps after the grasp, the named skill nodes' params changed (checked by load_variants)."""
    from skills.force_tracking_enclose.collect import skill_node

    rest = copy.deepcopy(st.rest)
    for node_name, params in over.items():
        node = skill_node(rest, node_name)
        node["params"] = {**node.get("params", {}), **params}
    return rest


def walk_variant(st: Station, seed: int, name: str, over: dict[str, Any], out: Path, trace: bool,
                 rest: bool = False) -> dict[str, Any]:
    from skills.force_tracking_enclose.collect import walk_node
    from vtbt.bt.skill import _STORAGE
    from vtbt.perception.enclosure import arm_enclosure

    w0 = time.monotonic()
    if rest:
        status, failed = st.tick(st.tree(rest_with(st, over)), 900.0)
    else:
        walk = copy.deepcopy(walk_node(st.doc))
        walk["params"].update(over)
        margin = {"skill": "collar_margin", "name": "margin",
                  "outputs": {"margin_m": "{margin_m}", "free_arm_inside": "{free_arm_inside}",
                              "collar_at_top": "{collar_at_top}"}}
        status, failed = st.tick(st.tree([{"name": "walk_and_measure", "parallel": [walk, margin], "success": "one"},
                                          *st.tail]), 420.0)
    t = st.truth()
    hung = arm_enclosure(t.vertices["shirt"], t.labels["faces"], t.points["hanger"], t.points["left_tip"]).enclosed
    if trace:
        from vtbt.backends.mujoco.garments import shirt_of

        np.savez_compressed(out / f"s{seed}_{name}.npz", t=np.array([r[0] for r in st.trace]),
                            V=np.array([r[1] for r in st.trace]), tcp=np.array([r[2] for r in st.trace]),
                            shirt=np.array(shirt_of(st.backend.model).name))
        (out / f"s{seed}_{name}_contacts.json").write_text(json.dumps(st.touches))
    get = lambda k: None if _STORAGE.get(k) is None else float(_STORAGE[k])  # noqa: E731
    return {"seed": seed, "variant": name, "status": status, "failed": failed, "left_arm_enclosed": bool(hung),
            "margin_m": get("/margin_m"), "free_arm_inside": get("/free_arm_inside"),
            "peak_force_px": get("/peak_force_px"), "peak_shear_n": get("/peak_shear_n"),
            "walked_again": _STORAGE.get("/trajectory_2") is not None, "let_go": st.let_go,
            "collar_at_top": [_STORAGE[k] for k in ("/collar_at_top", "/collar_at_top_2")
                              if _STORAGE.get(k) is not None],
            **{k: np.asarray(_STORAGE[f"/{k}"], float).round(4).tolist() for k in ("trajectory", "forces", "forces_n")
               if _STORAGE.get(f"/{k}") is not None},  # the (first) walk's path and shear, to plot or compare
            "wall_s": round(time.monotonic() - w0, 1)}


def held_part(model: Any, vertices: np.ndarray, x_grasp: Any) -> dict[str, Any]:
    """What the pinch holds, in the shirt's own terms: the three cloth vertices nearest the grasp as
    (layer f/b/s, column from the left edge, row down from the shoulder, cm away), and how far the
    collar's left end is from it. Why: one search line finds an edge on every seed, but the cloth at
    that edge is the shoulder on one and the back 20 cm below it on another (the medium at z 0.41,
    closed at 20 N, seeds 1 and 0), and that, not the edge's x alone, is what the walk then moves.
    ``model``: the station's MuJoCo model (the shirt it carries); empty for a model without one."""
    from vtbt.backends.mujoco.garments import Hanger, shirt_mesh, shirt_of

    try:
        shirt = shirt_of(model)
    except ValueError:
        return {}
    mesh = shirt_mesh(shirt, Hanger())
    label = cloth_labels(mesh)
    d = np.linalg.norm(np.asarray(vertices, float) - np.asarray(x_grasp, float), axis=1)
    near = np.argsort(d)[:3]
    return {"nearest": [[*label[int(i)], round(100.0 * float(d[i]), 1)] for i in near],
            "collar_end_cm": round(100.0 * float(d[mesh.vertex(shirt.neck[0], 0)]), 1)}


LAYERS = {"s": "seam", "f": "front", "b": "back"}  # a shirt vertex's layer, as the lines name it


def cloth_labels(mesh: Any) -> dict[int, tuple[str, int, int]]:
    """Each vertex of a ``ShirtMesh`` as (layer f/b/s, column from the left edge, row down from the shoulder)."""
    return {i: key for key, i in mesh.index.items()}


def held_text(held: dict[str, Any]) -> str:
    """``held_part`` as the tail of a grasp line (nothing for a station without a shirt)."""
    if not held:
        return ""
    first = held["nearest"][0]
    return (f"; holds the {LAYERS[first[0]]} at column {first[1]}, row {first[2]} ({first[3]:.1f} cm), "
            f"the collar's end {held['collar_end_cm']:.1f} cm away")


def run_seed(robot: str, seed: int, variants: dict[str, dict[str, Any]], jobs: int, out: Path,
             trace: bool, search_z: float | None = None, rest: bool = False,
             grasp_params: dict[str, dict[str, Any]] | None = None, search_dz: float = 0.0) -> list[dict[str, Any]]:
    from vtbt.bt.skill import _STORAGE

    st = Station(robot, search_z, trace, grasp_params, search_dz)
    st.backend.start(seed)
    _STORAGE.clear()
    status, failed = st.tick(st.tree(st.grasp_steps), 300.0)
    grasp = {"seed": seed, "variant": "(grasp)", "status": status, "failed": failed,
             "x_grasp": np.asarray(_STORAGE.get("/x_grasp", [np.nan] * 3), float).round(4).tolist()}
    if status == "SUCCESS":
        grasp["held"] = held_part(st.backend.model, st.truth().vertices["shirt"], grasp["x_grasp"])
    print(f"seed {seed}: grasp {status} at {grasp['x_grasp']}{held_text(grasp.get('held', {}))}", flush=True)
    if status != "SUCCESS" or not variants:
        return [grasp]
    running: dict[int, Path] = {}
    results = [grasp]

    def reap() -> None:
        pid, _ = os.wait()
        f = running.pop(pid)
        try:
            results.append(json.loads(f.read_text()))
        except (OSError, ValueError):
            results.append({"seed": seed, "variant": f.stem.split("_", 1)[1], "status": "ERROR", "failed": ["(crashed)"]})
        f.unlink(missing_ok=True)
        print(table([results[-1]], header=False), flush=True)

    for name, over in variants.items():
        while len(running) >= jobs:
            reap()
        f = out / f".s{seed}_{name}.json"
        pid = os.fork()
        if pid == 0:  # the child walks from this very moment and exits
            code = 0
            try:
                r = walk_variant(st, seed, name, over, out, trace, rest)
            except Exception as e:  # noqa: BLE001 - reported as the variant's result
                r = {"seed": seed, "variant": name, "status": "ERROR", "failed": [f"{type(e).__name__}: {e}"]}
                code = 1
            f.write_text(json.dumps(r))
            os._exit(code)
        running[pid] = f
    while running:
        reap()
    return results


def slipped(let_go: dict[str, Any] | None) -> str:
    """The pinch let go before the tree released it: the shirt slipped out (its pull beat the pinch's friction)."""
    if not let_go or let_go["released"]:
        return ""
    x, z = let_go["tcp_xz"]
    return f"(slipped out during {let_go['during']} at x {x:.3f} z {z:.3f}) "


def table(results: list[dict[str, Any]], header: bool = True) -> str:
    rows = []
    if header:
        rows.append(f"{'seed':>4}  {'variant':<16} {'hung':<5} {'margin':>8} {'inside':>7} {'peak px':>8} {'peak N':>7}  failed")
    for r in results:
        if r["variant"] == "(grasp)":
            rows.append(f"{r['seed']:>4}  grasp {r['status']} at {r.get('x_grasp')}{held_text(r.get('held', {}))}")
            continue
        fmt = lambda v, f, scale=1.0: "-" if v is None else format(scale * v, f)  # noqa: E731
        rows.append(f"{r['seed']:>4}  {r['variant']:<16} {'yes' if r['status'] == 'SUCCESS' else 'no':<5} "
                    f"{fmt(r.get('margin_m'), '+.1f', 100.0):>6}cm {fmt(r.get('free_arm_inside'), '.2f'):>7} "
                    f"{fmt(r.get('peak_force_px'), '.1f'):>8} {fmt(r.get('peak_shear_n'), '.1f'):>7}  "
                    f"{'(walked again) ' if r.get('walked_again') else ''}{slipped(r.get('let_go'))}"
                    f"{'(at the top: ' + ', '.join(r['collar_at_top']) + ') ' if r.get('collar_at_top') else ''}"
                    f"{', '.join(r.get('failed', []))}")
    return "\n".join(rows)


def tally(results: list[dict[str, Any]]) -> str:
    """Per variant: how many of its walks hung, and from which seeds. Why: ten bench runs of three
    variants are thirty rows, and the comparison is the count; a grasp that failed has no walk and
    is counted apart."""
    by: dict[str, list[int]] = {}
    hung: dict[str, list[int]] = {}
    for r in results:
        if r["variant"] != "(grasp)":
            by.setdefault(r["variant"], []).append(r["seed"])
            if r["status"] == "SUCCESS":
                hung.setdefault(r["variant"], []).append(r["seed"])
    lost = [r["seed"] for r in results if r["variant"] == "(grasp)" and r["status"] != "SUCCESS"]
    rows = [f"{name}: {len(hung.get(name, []))}/{len(seeds)} hung"
            + (f" (seeds {', '.join(map(str, hung[name]))})" if hung.get(name) else "") for name, seeds in by.items()]
    if lost:
        rows.append(f"grasp failed (no walk): seeds {', '.join(map(str, lost))}")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    from skills.force_tracking_enclose.behaviour import ForceTrackingEnclose
    from skills.force_tracking_enclose.collect import STATION, write_atomic
    from vtbt.errors import VtbtError

    ap = argparse.ArgumentParser(prog="tests/bench/hanging_walks.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--robot", default=STATION, help="the hanging station (default: the medium shirt)")
    ap.add_argument("--seeds", type=int, nargs="+", default=None, help="default: 0")
    ap.add_argument("--variants", help="YAML: variant name -> the walk's params it changes (default: the tree's "
                                       "walk and the fixed-position one)")
    ap.add_argument("--search-z", type=float, default=None, help="height of the grasp search line (m; default: the tree's)")
    ap.add_argument("--bench-runs", type=int, nargs="+", default=None, metavar="K",
                    help="instead of --seeds / --search-z: run K of vtbt bench hanging (its seed, its search line "
                         "moved as the bench moves it, +-2 cm)")
    ap.add_argument("--jobs", type=int, default=2, help="walks simulated at once")
    ap.add_argument("--out", default="bench/hanging_walks", help="results.json (and --trace files) go here")
    ap.add_argument("--trace", action="store_true", help="keep the cloth and tool every second of each walk")
    ap.add_argument("--grasp-param", action="append", default=[], metavar="NODE.PARAM=VALUE",
                    help="change a param of a skill node before the grasp (YAML value; repeatable), "
                         "e.g. search.grasp_offset_m=0.005")
    ap.add_argument("--grasp-only", action="store_true", help="only grasp: print what each seed's grasp holds")
    ap.add_argument("--rest", action="store_true", help="run all the tree does after the grasp (its watches beside "
                                                        "the walk too); variants: skill node name -> params")
    ns = ap.parse_args(argv)
    if ns.bench_runs is not None and (ns.search_z is not None or ns.seeds is not None):
        print("error: --bench-runs sets each run's seed and search line: give it without --seeds or --search-z",
              file=sys.stderr)
        return 2
    try:
        variants = {} if ns.grasp_only else load_variants(ns.variants, set(ForceTrackingEnclose.params), ns.rest)
        grasp = grasp_changes(ns.grasp_param)
    except VtbtError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ["LP_NUM_THREADS"] = "0"  # llvmpipe's render threads do not survive fork(): render in the caller's
    out = Path(ns.out)
    out.mkdir(parents=True, exist_ok=True)
    if ns.bench_runs is not None:  # (seed, search height, search line's move) per run
        from skills.force_tracking_enclose.bench import run_search_dz

        runs = [(k, None, run_search_dz(k)) for k in ns.bench_runs]
    else:
        runs = [(seed, ns.search_z, 0.0) for seed in ns.seeds or [0]]
    results: list[dict[str, Any]] = []
    for seed, search_z, dz in runs:
        if ns.bench_runs is not None:
            print(f"bench run {seed}: seed {seed}, search line moved {100 * dz:+.2f} cm", flush=True)
        results += run_seed(ns.robot, seed, variants, max(1, ns.jobs), out, ns.trace, search_z, ns.rest, grasp, dz)
    print(table(results))
    print(tally(results))
    write_atomic(out / "results.json", lambda tmp: Path(tmp).write_text(json.dumps(
        {"command": "tests/bench/hanging_walks.py " + " ".join(argv if argv is not None else sys.argv[1:]),
         "variants": variants, "results": results}, indent=1)))
    print(f"results: {out / 'results.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
