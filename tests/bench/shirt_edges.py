"""Where each shirt's left edge lies at each height, seen by the station's front camera, seed by seed.

    MUJOCO_GL=egl .venv/bin/python tests/bench/shirt_edges.py --shirts medium stiff_large --seeds 0 1 2

Why: Algorithm 1 searches at one height, and the bench moves that height by up to 2 cm (the
paper's Fig. 8). Where the edge runs steeply the grasp then holds the same part of the shirt;
where it runs flat (near the shoulder) it lands centimetres further in, and the same path from
there is another motion of the shirt. Each seed's episode is started and the tree's own first
steps run (open, to the ready pose, the look at the bare arm), and that frame's cloth, in a box
about the hanger plane, gives the edge per height. Printed per shirt: the edge x per seed and
height, then per height the median over seeds, their spread (max - min) and the median drift
over +-``--jitter`` (how far the edge moves when the search line does). ~15 s of a core per seed.

``--at 0.41`` prints instead, per seed, the edge at that height with its depth (world y) as the
camera sees it (``edge_point``, as the tree's ``search_line_from_view`` takes it) beside the scene's
leftmost cloth vertex within 2.5 cm of that height (layer, column, row; x, y): how far in front of or
behind the hanger plane the edge hangs, and which part of the shirt it is.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "bench"))

LOOK = "see_the_bare_arm"  # the tree's step that takes the frame (written to the blackboard as bare_view)
# the cloth's region in the station: around the hanger plane (y = 0; stiff large's seam hangs 6 cm
# behind it), below the hanger's arms, right of the ready pose (the fingers), left of the clamp
CLOTH_BOX = ((0.52, -0.14, 0.25), (1.0, 0.10, 0.62))


def edges(robot: str, seed: int, heights: np.ndarray) -> np.ndarray:
    from vtbt.perception.edge_profile import edge_profile

    return edge_profile(seen_cloth(robot, seed)[0], heights)


def edge_at(robot: str, seed: int, z: float) -> str:
    """The edge at height ``z`` as seen, beside the scene's leftmost cloth vertex near that height."""
    from hanging_walks import LAYERS, cloth_labels
    from vtbt.backends.mujoco.garments import Hanger, shirt_mesh, shirt_of
    from vtbt.perception.edge_profile import edge_point

    P, st = seen_cloth(robot, seed)
    e = edge_point(P, z)
    V = st.truth().vertices["shirt"]
    near = np.flatnonzero(np.abs(V[:, 2] - z) < 0.025)
    seen = "no cloth seen" if e is None else f"seen x {e[0]:.3f} y {e[1]:+.3f}"
    if not len(near):
        return f"{seen}; no cloth vertex within 2.5 cm of z {z:.3f}"
    i = near[np.argmin(V[near, 0])]
    layer, column, row = cloth_labels(shirt_mesh(shirt_of(st.backend.model), Hanger()))[int(i)]
    return f"{seen}; the scene's leftmost: the {LAYERS[layer]} at column {column}, row {row}, x {V[i, 0]:.3f} y {V[i, 1]:+.3f}"


def seen_cloth(robot: str, seed: int) -> tuple[np.ndarray, object]:
    """The cloth's points in the tree's own look at the bare arm, and the station at that moment."""
    from hanging_walks import Station
    from vtbt.bt.skill import _STORAGE
    from vtbt.errors import VtbtError
    from vtbt.perception.edge_profile import Box, frame_points

    st = Station(robot)
    names = [s.get("name") for s in st.grasp_steps]
    if LOOK not in names:
        raise VtbtError(f"the hanging tree has no step named '{LOOK}' before the grasp: nothing takes the frame")
    st.backend.start(seed)
    _STORAGE.clear()
    status, failed = st.tick(st.tree(st.grasp_steps[: names.index(LOOK) + 1]), 60.0)
    if status != "SUCCESS":
        raise VtbtError(f"seed {seed}: the steps up to '{LOOK}' did not succeed: {'; '.join(failed)}")
    return frame_points(_STORAGE["/bare_view"], Box(*CLOTH_BOX)), st


def main(argv: list[str] | None = None) -> int:
    from skills.force_tracking_enclose.bench import JITTER_M, SHIRTS, _setup
    from vtbt.errors import VtbtError
    from vtbt.perception.edge_profile import edge_drift

    ap = argparse.ArgumentParser(prog="tests/bench/shirt_edges.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--shirts", nargs="+", default=["medium"], choices=SHIRTS)
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(10)))
    ap.add_argument("--low", type=float, default=0.34, help="lowest height (world z, m)")
    ap.add_argument("--high", type=float, default=0.52, help="highest height (world z, m)")
    ap.add_argument("--jitter", type=float, default=JITTER_M, help="the search line's move either way (m)")
    ap.add_argument("--at", type=float, default=None, metavar="Z",
                    help="print the edge at this height with its depth, and the scene's leftmost cloth there")
    ns = ap.parse_args(argv)
    if ns.at is not None:
        os.environ.setdefault("MUJOCO_GL", "egl")
        for shirt in ns.shirts:
            for seed in ns.seeds:
                try:
                    print(f"{shirt} seed {seed}: {edge_at(_setup(shirt), seed, ns.at)}", flush=True)
                except VtbtError as e:
                    print(f"error: {shirt}: {e}", file=sys.stderr)
                    return 1
        return 0
    if not ns.low < ns.high:
        print(f"error: --low {ns.low} must be under --high {ns.high}", file=sys.stderr)
        return 2
    os.environ.setdefault("MUJOCO_GL", "egl")
    heights = np.round(np.arange(ns.high, ns.low - 1e-9, -0.01), 3)
    head = f"{'z (m)':<8} " + " ".join(f"{z:5.2f}" for z in heights)
    for shirt in ns.shirts:
        print(f"{shirt}: left edge x (m) seen by the front camera", flush=True)
        print(head)
        rows = []
        for seed in ns.seeds:
            try:
                rows.append(edges(_setup(shirt), seed, heights))
            except VtbtError as e:
                print(f"error: {shirt}: {e}", file=sys.stderr)
                return 1
            print(f"{'seed ' + str(seed):<8} " + " ".join(f"{x:5.3f}" for x in rows[-1]), flush=True)
        E = np.array(rows)
        drift = np.array([edge_drift(heights, r, ns.jitter) for r in E])
        with warnings.catch_warnings():  # a height no seed's cloth reaches is NaN, and says so
            warnings.simplefilter("ignore", RuntimeWarning)
            figures = {"median": np.nanmedian(E, axis=0), "spread": np.nanmax(E, axis=0) - np.nanmin(E, axis=0),
                       f"drift{100 * ns.jitter:.0f}cm": np.nanmedian(drift, axis=0)}
        for label, row in figures.items():
            print(f"{label:<8} " + " ".join(f"{x:5.3f}" for x in row))
    return 0


if __name__ == "__main__":
    sys.exit(main())
