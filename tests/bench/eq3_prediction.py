"""How well Eq. 3's corrected field N_t = A N_o + b predicts what a walk reads next, on the bench's
kept fixed-path walks (bench/hanging/runs, in git).

    .venv/bin/python tests/bench/eq3_prediction.py [--shirts medium soft_small] [--horizon 10] \
        [--variant forget1:forget=1.0 --variant prior6:prior_points=6]

Why: Algorithm 2 moves the path where N_t predicts more shear than the demonstration's, so it can
only help where N_t predicts the readings ahead better than the uncorrected N_o does. A fixed walk
never moves its path, so every tracker fed its readings one by one (as the walk would have fed them,
rebased as the tree's ``rebase`` does) sees the same path, and its prediction of the next
``--horizon`` waypoints' readings can be scored against what was read there. Printed per shirt: the
median and p90 error (px) of N_t with the tree's walk params (``shipped``) and with each
``--variant`` (NAME:param=value,... over the tree's params), each beside N_o's and the
demonstration's own profile's on the same steps (those where that Eq. 3 is fitted); how many of
the walks that tracker would have moved off the fixed path (and the earliest waypoint it would), and
how many of its fits mirror N_o (det A <= 0: no stiffer, softer or offset shirt gives one; the
walk's ``proper_fit_only`` moves nothing through them). Seconds; no simulation.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


def variant(text: str) -> tuple[str, dict[str, float]]:
    name, _, body = text.partition(":")
    if not name or not body:
        raise argparse.ArgumentTypeError(f"--variant {text!r}: NAME:param=value[,param=value]")
    changes = {}
    for item in body.split(","):
        key, _, value = item.partition("=")
        try:
            changes[key.strip()] = float(value)  # a flag as 0 or 1
        except ValueError:
            raise argparse.ArgumentTypeError(f"--variant {text!r}: {item!r} is not param=number") from None
    return name, changes


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="tests/bench/eq3_prediction.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--shirts", nargs="+", default=["medium", "soft_small"])
    ap.add_argument("--horizon", type=int, default=10, help="waypoints ahead scored (Eq. 4's horizon in the tree)")
    ap.add_argument("--runs", default=str(ROOT / "bench" / "hanging" / "runs"), help="kept bench runs")
    ap.add_argument("--variant", type=variant, action="append", default=[], metavar="NAME:PARAM=VALUE,...")
    args = ap.parse_args(argv)

    import skills  # noqa: F401 - register the skills
    from skills.force_tracking_enclose.behaviour import ForceTrackingEnclose, tracker_options
    from skills.force_tracking_enclose.collect import task_tree, walk_node
    from skills.force_tracking_enclose.demo import read_demo
    from skills.force_tracking_enclose.model import ForceTracker
    from skills.force_tracking_enclose.train import load_field

    params = walk_node(task_tree())["params"]
    for name, changes in args.variant:
        unknown = set(changes) - set(ForceTrackingEnclose.params)
        if unknown:
            ap.error(f"--variant {name}: no such walk param {sorted(unknown)}")
    variants = {"shipped": {}, **dict(args.variant)}
    X_d, F_d, _ = read_demo(params["demo"])
    No = load_field(params["field"])
    for shirt in args.shirts:
        # per tracker, on the steps where its Eq. 3 is fitted: its error, N_o's and the demonstration's
        errors: dict[str, list[tuple[float, float, float]]] = {n: [] for n in variants}
        first_moves: dict[str, list[int]] = {n: [] for n in variants}  # per walk moved: the first waypoint moved
        mirrored, fits = {n: 0 for n in variants}, {n: 0 for n in variants}  # steps fitted, and of them mirrored
        walks = sorted(Path(args.runs).glob(f"{shirt}_fixed_*.json"))
        for f in walks:
            run = json.loads(f.read_text())["result"]
            T = np.array(run["trajectory"]) - np.asarray(run["x_grasp"], float)[[0, 2]]
            F = np.array(run["forces"])
            F = F - (F[0] - F_d[0])  # rebased, as the tree's walk compares them
            P = No.numpy(T)
            trackers = {n: ForceTracker(No, X_d, F_d, **tracker_options({**params, **ch})) for n, ch in variants.items()}
            moved: dict[str, int | None] = {n: None for n in variants}
            for t in range(len(T) - 1):
                ahead = slice(t + 1, min(len(T), t + 1 + args.horizon))
                for n, tr in trackers.items():
                    nxt = tr.next_waypoint(t, T[t], F[t])
                    if moved[n] is None and np.abs(nxt - X_d[t + 1]).max() > 1e-9:
                        moved[n] = t + 1
                    if tr.active:
                        fits[n] += 1
                        mirrored[n] += bool(np.linalg.det(tr.A) <= 0)
                        errors[n] += zip(np.linalg.norm(P[ahead] @ tr.A.T + tr.b - F[ahead], axis=1),
                                         np.linalg.norm(P[ahead] - F[ahead], axis=1),
                                         np.linalg.norm(F_d[ahead] - F[ahead], axis=1))
            for n, k in moved.items():
                if k is not None:
                    first_moves[n].append(k)
        if not walks:
            print(f"{shirt}: no kept fixed walks in {args.runs}")
            continue
        print(f"{shirt} ({len(walks)} fixed walks): error of the next {args.horizon} readings where Eq. 3 is fitted, "
              f"median/p90 px")
        for n, e in errors.items():
            if not e:
                print(f"  {n:12s} never fitted")
                continue
            e = np.array(e)
            med, p90 = np.median(e, axis=0), np.percentile(e, 90, axis=0)
            moves = (f"moves {len(first_moves[n])}/{len(walks)} walks"
                     + (f" (first at waypoint {min(first_moves[n])})" if first_moves[n] else ""))
            print(f"  {n:12s} N_t {med[0]:.2f}/{p90[0]:.2f}   N_o {med[1]:.2f}/{p90[1]:.2f}   "
                  f"demonstration {med[2]:.2f}/{p90[2]:.2f}   ({len(e)} predictions)   {moves}   "
                  f"mirrored fits {mirrored[n]}/{fits[n]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
