"""``vtbt bench hanging``: the T-shirt paper's Table I and Fig. 10 on the five simulated shirts.

Each run is the whole task tree (``trees/hang_tshirt.yaml``: search, grasp, enclose, release,
verify) in its own ``vtbt run``, once with the proposed force tracking and once with the
fixed-position trajectory, from the same seeded start state and the same search-line height
(jittered by +-2 cm per run, the paper's Fig. 8). Success is the tree's own verdict: the shirt
hangs on both hanger arms after release, judged from the simulation state. The margin is
``collar_margin``'s reading (the collar end past the free tip when the gripper reaches the tip's
height); each run in ``results.json`` also keeps how much of the free arm was inside the shirt as
it was let go (``free_arm_inside``), what the front camera made of it (``free_arm_covered``) and,
for a tree that walks a second time (the shipped one no longer does), whether it did
(``walked_again``; the peak shear is then the larger of the two walks', and the second walk's
profile is kept beside the first's, which Fig. 10 shows). Per-step compute of the
tracking update (Eq. 3 + Eq. 4) is timed in this process on the shipped field and demonstration.

Writes ``results.json`` (every run), ``table1.txt`` and ``fig10_<shirt>.png`` under ``--out``.
Each finished run is also kept in ``--out/runs/`` under a key of its inputs (the tree with its
search height, the station's files but the other shirts', the robot's, the demonstration, the
field, the seed), so an interrupted benchmark - a full one is hours of simulation - resumes where
it stopped and a changed input reruns only what it touches.
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import json
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from vtbt.commands import register_command
from vtbt.errors import VtbtError

from .collect import run_tree, search_line_raised, task_tree, walk_node, walk_nodes, write_atomic
from .demo import resolve

SHIRTS = ["medium", "soft_small", "soft_large", "stiff_small", "stiff_large"]
METHODS = {"proposed": "tracking", "fixed": "fixed"}
VERDICT_LINES = ("SUCCESS", "FAILURE", "HALTED", "failed:", "vtbt: error")


def _setup(shirt: str) -> str:
    return "robots/tshirt_hanging/" + ("setup.yaml" if shirt == "medium" else f"{shirt}.yaml")


JITTER_M = 0.02  # the search line's height is jittered by up to this either way (the paper's Fig. 8: 2 cm)


def run_search_dz(run: int, jitter: float = JITTER_M) -> float:
    """How far run ``run`` of the bench moves the search line (m): the same for every shirt and
    method, and for tests/bench/hanging_walks.py --bench-runs, which forks that run's grasp."""
    return float(np.random.default_rng(1000 + run).uniform(-jitter, jitter))


def tree_for(doc: dict, method: str, search_dz: float) -> dict:
    """The task tree with the enclosing method chosen and the search line moved by ``search_dz``."""
    doc = copy.deepcopy(doc)
    for walk in walk_nodes(doc):  # every walk the tree has (a walk again too, if it has one)
        walk["params"] = {**walk.get("params", {}), "method": method}
    doc["blackboard"] = search_line_raised(doc.get("blackboard", {}), search_dz)
    return doc


def verdict_of(said: str) -> str:
    """What ``vtbt run`` said of the outcome: its status line and the failed node's reason (not the
    log's path, not a library's warnings)."""
    return " ".join(line.strip() for line in said.splitlines() if line.strip().startswith(VERDICT_LINES))


def run_one(doc: dict, robot: str, seed: int, max_time_s: float = 400.0) -> dict[str, Any]:
    t0 = time.perf_counter()
    rc, bb, said_text = run_tree(doc, robot, seed, max_time_s)
    return {"success": rc == 0, "rc": rc, "wall_s": time.perf_counter() - t0,
            "margin_m": bb.get("margin_m"),
            "peak_force_px": max((bb[k] for k in ("peak_force_px", "peak_force_px_2") if bb.get(k) is not None), default=None),
            "free_arm_inside": bb.get("free_arm_inside"), "free_arm_covered": bb.get("free_arm_covered"),
            "collar_at_top": [bb[k] for k in ("collar_at_top", "collar_at_top_2") if bb.get(k) is not None],
            "walked_again": bb.get("peak_force_px_2") is not None,
            "peak_shear_n": bb.get("peak_shear_n"), "forces_n": bb.get("forces_n", []),
            "forces": bb.get("forces", []), "trajectory": bb.get("trajectory", []),
            "forces_2": bb.get("forces_2", []), "trajectory_2": bb.get("trajectory_2", []),
            "x_grasp": bb.get("x_grasp"), "stopped_by": bb.get("stopped_by"), "slipped": bb.get("pinch_slipped"),
            "verdict": verdict_of(said_text)}


def run_key(tree: dict, setup: str, files: list[str], seed: int, skip: list[str] = ()) -> str:
    """Digest of the inputs one run's outcome depends on: the tree, every file of the station's
    folder (setups, scenes, episode, start states) but those whose names hold one of ``skip`` (the
    other shirts': regenerating one shirt's start state leaves the others' kept runs), of each robot
    it mounts, ``files`` and the seed. Code is not in it: after changing a skill or the backend,
    delete the kept runs."""
    import yaml

    h = hashlib.sha256(yaml.safe_dump(tree, sort_keys=True).encode())
    setup_path = resolve(setup)
    robots = [setup_path.parent / r["robot"] for r in yaml.safe_load(setup_path.read_text()).get("robots", [])]
    for folder in [setup_path.parent, *robots]:
        for f in sorted(p for p in folder.resolve().rglob("*") if p.is_file()):
            if folder == setup_path.parent and any(name in f.name for name in skip):
                continue
            h.update(f.read_bytes())
    for f in files:
        h.update(resolve(f).read_bytes())
    h.update(str(seed).encode())
    return h.hexdigest()[:16]


def other_shirts(shirt: str) -> list[str]:
    """What names the other shirts' files in the station (``run_key``'s ``skip``)."""
    return [s for s in SHIRTS if s != shirt]


def cached_run(folder: Path, name: str, key: str, run: Any) -> dict[str, Any]:
    """``run()``'s result, or the one kept in ``folder/name.json`` under the same key."""
    path = folder / f"{name}.json"
    try:
        kept = json.loads(path.read_text())
        if kept.get("key") == key:
            return kept["result"]
    except (OSError, ValueError, KeyError, AttributeError):
        pass
    r = run()
    write_atomic(path, lambda tmp: Path(tmp).write_text(json.dumps({"key": key, "result": r})))
    return r


def step_compute_ms(demo: str, field: str, options: dict[str, Any] | None = None, n: int = 200) -> dict[str, float]:
    """Median and p90 wall time of one ForceTracker update (Eq. 3 + Eq. 4) once Eq. 3 is active,
    with the tracker set up as the tree's walk sets it (``options``)."""
    from .demo import load_demo
    from .model import ForceTracker
    from .train import load_field

    import torch

    torch.set_num_threads(1)  # as a control process would run it (tests/bench/force_tracking.py does too)
    X_d, F_d = load_demo(demo)
    No = load_field(str(resolve(field)))
    rng = np.random.default_rng(0)
    times = []
    while len(times) < n:
        tr = ForceTracker(No, X_d, F_d, **(options or {}))
        x = X_d[0].copy()
        for t in range(len(X_d) - 1):
            F = 1.3 * F_d[t] + rng.normal(0, 0.2, 2) + 0.5  # a stiffer shirt than the demonstration's
            t0 = time.perf_counter()
            nxt = tr.next_waypoint(t, x, F)
            dt = time.perf_counter() - t0
            if tr.active:  # an update that fitted Eq. 3 and solved Eq. 4 (not the warm-up)
                times.append(dt * 1e3)
            x = nxt if nxt is not None else X_d[t + 1]
    a = np.array(times[:n])
    return {"median_ms": float(np.median(a)), "p90_ms": float(np.percentile(a, 90)), "n": len(a)}


def _table(results: dict, shirts: list[str], runs: int, limit: float) -> str:
    lines = [f"Table I (simulated): successes of {runs} runs, mean safety margin (collar end past the tip)",
             f"{'shirt':<12}{'proposed':>10}{'margin':>9}{'fixed':>8}{'margin':>9}   peak shear, proposed"]
    for s in shirts:
        row = f"{s:<12}"
        for m, width in (("proposed", 10), ("fixed", 8)):
            rs = results[s][m]
            mg = [r["margin_m"] for r in rs if r["margin_m"] is not None]
            row += f"{sum(r['success'] for r in rs)}/{len(rs)}".rjust(width)
            row += (f"{100 * np.mean(mg):.1f} cm" if mg else "-").rjust(9)
        pk = [r["peak_force_px"] for r in results[s]["proposed"] if r["peak_force_px"] is not None]
        row += f"   {max(pk):.2f} px (limit {limit:g})" if pk else "   -"
        lines.append(row)
    def tally(title: str, label: Any) -> list[str]:
        """One line per shirt and method: how often each label (None: not recorded) came up on its failed runs."""
        rows = []
        for s in shirts:
            for m in METHODS:
                seen = [k for k in (label(r) for r in results[s][m] if not r["success"]) if k is not None]
                if seen:
                    rows.append(f"  {s} {m}: " + ", ".join(f"{k} {seen.count(k)}" for k in sorted(set(seen))))
        return [title, *rows] if rows else []

    lines += tally("failed runs, the collar at the top of the last walk that rose to the tip (collar_at_top):",
                   lambda r: r["collar_at_top"][-1] if r.get("collar_at_top") else None)
    peaks_n = [(s, [r["peak_shear_n"] for r in results[s]["proposed"] if r.get("peak_shear_n") is not None])
               for s in shirts]
    if any(n for _, n in peaks_n):  # (runs kept before it was recorded: left out)
        lines.append("the pad's own shear force estimate, peak over the proposed runs that recorded it:")
        lines += [f"  {s}: {max(n):.1f} N ({len(n)} of {len(results[s]['proposed'])} runs)" for s, n in peaks_n if n]
    lines += tally("failed runs, how the walk ended (end, force_limit, held_back, motion, timeout, slipped):",
                   lambda r: None if "stopped_by" not in r  # (runs kept before it was recorded: left out)
                   else ("slipped" if r.get("slipped") else r["stopped_by"]) or "no walk")
    return "\n".join(lines)


def _figure(path: Path, shirt: str, F_d: np.ndarray, runs: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(np.linalg.norm(F_d, axis=1), "k-", lw=2, label="demonstration (medium)")
    for m, style in (("fixed", "b--"), ("proposed", "rx-")):
        r = next((r for r in runs[m] if r["forces"]), None)
        if r is not None:
            ax.plot(np.linalg.norm(np.asarray(r["forces"]), axis=1), style, ms=3, label=f"{m} ({'ok' if r['success'] else 'failed'})")
    ax.set_xlabel("waypoint")
    ax.set_ylabel("shear |F| (mean marker px)")
    ax.set_title(f"{shirt}: force profiles (cf. the paper's Fig. 10)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    try:
        write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=120))
    finally:
        plt.close(fig)


def _write(path: Path, text: str) -> None:
    write_atomic(path, lambda tmp: Path(tmp).write_text(text))


@register_command("bench", "hanging", "Table I and Fig. 10 of the T-shirt paper: proposed vs fixed-position on five shirts")
def bench_hanging(argv: list[str]) -> int:
    from tqdm import tqdm

    ap = argparse.ArgumentParser(prog="vtbt bench hanging")
    ap.add_argument("--runs", type=int, default=10, help="runs per shirt and method (the paper: 10)")
    ap.add_argument("--shirts", nargs="*", default=SHIRTS, choices=SHIRTS)
    ap.add_argument("--jitter", type=float, default=JITTER_M, help="search-line height jitter, +- m (Fig. 8)")
    ap.add_argument("--jobs", type=int, default=2, help="runs simulated at once")
    ap.add_argument("--out", default="bench/hanging", help="folder for results.json, table1.txt, fig10_*.png")
    ns = ap.parse_args(argv)
    from .behaviour import ForceTrackingEnclose, tracker_options

    doc = task_tree()
    walk = walk_node(doc)
    demo, field = walk["params"]["demo"], walk["params"]["field"]
    limit = float(ForceTrackingEnclose.filled_params(walk["params"])["force_limit_px"])  # the walk's own
    resolve(demo), resolve(field)  # fail now, not after an hour of runs
    out = Path(ns.out)
    out.mkdir(parents=True, exist_ok=True)

    compute = step_compute_ms(demo, field, tracker_options(walk["params"]))
    print(f"tracking update (Eq. 3 + Eq. 4): median {compute['median_ms']:.2f} ms, p90 {compute['p90_ms']:.2f} ms "
          f"over {compute['n']} steps (target: median <= 5 ms)")

    jobs = []
    for s in ns.shirts:
        for k in range(ns.runs):
            dz = run_search_dz(k, ns.jitter)
            for m, method in METHODS.items():
                jobs.append((s, m, k, dz, tree_for(doc, method, dz)))
    results: dict[str, dict[str, list]] = {s: {m: [None] * ns.runs for m in METHODS} for s in ns.shirts}
    kept = out / "runs"

    def job(s: str, m: str, k: int, tree: dict) -> dict[str, Any]:
        setup = _setup(s)
        key = run_key(tree, setup, [demo, field], k, skip=other_shirts(s))
        return cached_run(kept, f"{s}_{m}_{k}", key, lambda: run_one(tree, setup, k))

    with ThreadPoolExecutor(max_workers=max(1, ns.jobs)) as pool, tqdm(total=len(jobs), desc="hanging runs") as bar:
        futures = {pool.submit(job, s, m, k, tree): (s, m, k, dz) for s, m, k, dz, tree in jobs}
        for fut in futures:
            s, m, k, dz = futures[fut]
            r = fut.result()
            r.update(seed=k, search_dz_m=dz)
            results[s][m][k] = r
            bar.update(1)
            bar.set_postfix_str(f"{s} {m} #{k}: {'ok' if r['success'] else 'failed'}")
    from .demo import load_demo

    _, F_d = load_demo(demo)
    table = _table(results, ns.shirts, ns.runs, limit)
    print(table)
    over = [(s, r["seed"]) for s in ns.shirts for r in results[s]["proposed"]
            if r["peak_force_px"] is not None and r["peak_force_px"] > limit]
    print(f"peak shear within the {limit:g} px limit in every proposed run: {'yes' if not over else 'no ' + str(over)}")
    _write(out / "table1.txt", table + "\n")
    _write(out / "results.json", json.dumps({"command": "vtbt bench hanging " + " ".join(argv),
                                             "step_compute": compute, "results": results}, indent=1))
    for s in ns.shirts:
        _figure(out / f"fig10_{s}.png", s, F_d, results[s])
    print(f"wrote {out}/results.json, table1.txt and fig10_<shirt>.png")
    return 0
