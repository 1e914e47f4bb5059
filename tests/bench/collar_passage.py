"""How the held collar passes the free hanger arm, second by second, from a walk's trace
(``hanging_walks.py --trace`` writes ``s<seed>_<variant>.npz``).

    .venv/bin/python tests/bench/collar_passage.py /tmp/walks/s7_shipped.npz

Why: the bench tells a walk's end (force limit, held back, short), not what the cloth did on the
way. The tip enters the shirt only between the neckline's front and back edges. On the medium's
bench run 0 (hung) no collar vertex touches the free arm until the tip is inside, the front edge
passing 2-5 cm in front of it; on stiff large's walks the collar lies on the arm inside its tip
and is dragged along it until it slips off. Per second: the safety margin (the paper's: collar end
past the tip), the part of the free arm inside the shirt (sampled as the tree's checks sample it),
how the collar passes the arm (``vtbt.perception.enclosure.collar_pass``), the front neck edge's
depth by the arm (``front_y``: median y of its vertices within 3 cm of the arm in the hanger plane;
the arm is at y 0), the back neck edge's (``back_y``), and which collar vertices lie on the arm
(within 1.2 cm of its axis).
"""

from __future__ import annotations

import argparse
import functools
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

ON_ARM_M = 0.012  # a vertex this near the free arm's axis lies on it (wire radius 7 mm, cloth 2 mm, slack)
BY_ARM_M = 0.03  # front neck vertices this near the arm in the hanger plane (x, z) tell the edge's depth


def _segment_distance(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distance of each point to the segment a-b, and where along it (0 at a, 1 at b)."""
    ab = b - a
    t = np.clip(((P - a) @ ab) / float(ab @ ab), 0.0, 1.0)
    return np.linalg.norm(P - (a + t[:, None] * ab), axis=1), t


@functools.lru_cache(maxsize=None)
def _collar(shirt: str) -> tuple[Any, dict[int, tuple], np.ndarray, dict[str, np.ndarray]]:
    """The shirt's mesh as built, its vertices' (layer, column, row), its neckline and that
    neckline's front and back edges: the same for every frame of a trace."""
    from vtbt.backends.mujoco.garments import SHIRTS, Hanger, shirt_mesh

    garment = SHIRTS[shirt]
    mesh = shirt_mesh(garment, Hanger())
    names = {i: k for k, i in mesh.index.items()}
    neck = np.array(mesh.neckline(garment))
    edges = {layer: np.array([i for i in neck if names[i][0] == layer]) for layer in "fb"}
    return mesh, names, neck, edges


def passage(V: np.ndarray, shirt: str) -> dict[str, Any]:
    """One frame of cloth vertices ``V`` (n x 3, world) of the station's ``shirt``: see the module."""
    from vtbt.backends.mujoco.garments import Hanger
    from vtbt.perception.enclosure import arm_enclosure, collar_pass, safety_margin

    mesh, names, neck, edges = _collar(shirt)
    if V.shape != mesh.points.shape:
        raise ValueError(f"{len(V)} vertices: not the {shirt} shirt's {len(mesh.points)}")
    hanger = Hanger()
    centre, tip = np.array(hanger.centre, float), hanger.tip(-1)
    enclosure = arm_enclosure(V, mesh.triangles, centre, tip)  # sampled as the tree's checks sample it
    margin = safety_margin(V[neck], tip)

    def depth_by_arm(layer: str) -> float | None:
        edge = edges[layer]
        near, _ = _segment_distance(V[edge] * [1.0, 0.0, 1.0], centre * [1, 0, 1], tip * [1, 0, 1])
        return float(np.median(V[edge[near < BY_ARM_M], 1])) if (near < BY_ARM_M).any() else None

    dist, along = _segment_distance(V[neck], centre, tip)
    on_arm = [(names[i], round(float(s), 2)) for i, d, s in zip(neck, dist, along) if d < ON_ARM_M]
    return {"margin_m": margin, "inside": enclosure.fraction, "passes": collar_pass(enclosure, margin),
            "front_y": depth_by_arm("f"), "back_y": depth_by_arm("b"), "collar_on_arm": on_arm}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trace", help="s<seed>_<variant>.npz from hanging_walks.py --trace")
    ap.add_argument("--shirt", help="the station's shirt the trace was walked on (traces name it; older ones do not)")
    ap.add_argument("--from-s", type=float, default=0.0, help="print from this time on (s)")
    ns = ap.parse_args(argv)
    from vtbt.backends.mujoco.garments import SHIRTS

    try:
        with np.load(ns.trace) as z:
            t, V = z["t"], z["V"]
            named = str(z["shirt"]) if "shirt" in z.files else None
    except (OSError, KeyError, ValueError) as e:
        print(f"{ns.trace}: not a hanging_walks.py --trace file (arrays t, V): {e}", file=sys.stderr)
        return 2
    shirt = ns.shirt or named
    why = (f"walked on {named}, not {ns.shirt}" if named and ns.shirt and named != ns.shirt
           else "names no shirt: pass --shirt" if shirt is None
           else f"unknown shirt {shirt!r} (one of {', '.join(SHIRTS)})" if shirt not in SHIRTS else None)
    if why:
        print(f"{ns.trace}: {why}", file=sys.stderr)
        return 2
    print("   t s  margin  inside  passes     front_y   back_y  collar vertices on the free arm (layer, column, row; along it)")
    for k in np.flatnonzero(t >= ns.from_s):
        try:
            p = passage(V[k], shirt)
        except ValueError as e:
            print(f"{ns.trace}: {e}", file=sys.stderr)
            return 2
        fy, by = ("-" if p[k_] is None else f"{100 * p[k_]:+.1f} cm" for k_ in ("front_y", "back_y"))
        on = ", ".join(f"{''.join(map(str, n))} {s:.2f}" for n, s in p["collar_on_arm"]) or "-"
        print(f"{t[k]:6.1f} {100 * p['margin_m']:+6.1f}cm  {p['inside']:5.2f}  {p['passes']:9s}  {fy:>8s} {by:>8s}  {on}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
