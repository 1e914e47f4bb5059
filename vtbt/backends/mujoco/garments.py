"""Garments as MuJoCo flexes, and the hanger scene of the T-shirt paper (Sec. IV-A).

A T-shirt body is a two-layer triangle mesh (``flexcomp type="direct"``): front (y < 0) and back
(y > 0) share the side seams and the shoulder seams, so the neckline is a closed boundary loop
that can be stretched over a hanger, as a real collar is. Sleeves are left out: they hang below
the hanger and play no part in the enclosing motion. Stiffness is young x thickness (the notes'
strip test: 50-2000 N/m spans soft to stiff knit).

The hanger lies in the plane y = 0 with its hook up; its right arm is inside the shirt and the
shirt's right neckline end and right shoulder are clamped to it (the paper fixes the end of the
right neckline; the other hand holds hanger and shirt). The left arm starts outside: the shirt's
left half hangs below it. ``python -m vtbt.backends.mujoco.garments`` writes the scenes and their
settled start states under ``robots/tshirt_hanging/``.
"""

from __future__ import annotations

import argparse
import io
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np


LOCK_VERTICES = 6  # cloth vertices a pinch can hold (equalities grasp_lock_0..5)
CLOTH_FRICTION = 0.8  # the shirts' sliding friction: on everything they touch, and so the pinch's (cloth lock)


@dataclass(frozen=True)
class Hanger:
    """A wire hanger: hook stem up from the centre, two arms sloping down to the tips."""

    centre: tuple[float, float, float] = (0.70, 0.0, 0.70)
    half_width_m: float = 0.17
    drop_m: float = 0.05
    radius_m: float = 0.007
    friction: float = 0.6

    def tip(self, side: int) -> np.ndarray:
        """side -1: the left (free) tip, +1: the right (inserted) one."""
        cx, cy, cz = self.centre
        return np.array([cx + side * self.half_width_m, cy, cz - self.drop_m])

    def arm_point(self, side: int, t: float) -> np.ndarray:
        c = np.array(self.centre, float)
        return c + t * (self.tip(side) - c)

    def surface_z(self, x: float) -> float:
        """Height of the arms' top surface above x (continued flat past the tips)."""
        u = min(abs(x - self.centre[0]), self.half_width_m + 0.02) / self.half_width_m
        return self.centre[2] - self.drop_m * u + self.radius_m


@dataclass(frozen=True)
class TShirt:
    name: str
    columns: int = 13  # across the body
    rows: int = 11  # down from the shoulders
    spacing_m: float = 0.0333
    neck: tuple[int, int] = (3, 9)  # neckline between these top-row columns
    young_pa: float = 1.5e5
    thickness_m: float = 1.0e-3
    mass_kg: float = 0.12
    layer_gap_m: float = 0.012
    front_scoop: int = 2  # rows the front neckline dips below the back one, as a T-shirt's does
    damping: float = 0.02
    self_collide: str = "auto"  # the two layers must not pass through each other
    rgba: tuple[float, float, float, float] = (0.30, 0.50, 0.80, 1.0)

    @property
    def stiffness_n_per_m(self) -> float:
        return self.young_pa * self.thickness_m


# The paper's five shirts (Fig. 5): (a) medium, trained; (b, d) soft small/large; (c, e) stiff.
# young x thickness 150 N/m for the medium knit, 60 N/m soft, 400 N/m stiff (the notes' strip test:
# 50-2000 N/m spans soft to stiff knit); sizes 0.94x / 1x / 1.06x.
SHIRTS = {
    "medium": TShirt("medium"),
    "soft_small": TShirt("soft_small", spacing_m=0.0313, young_pa=6.0e4, rgba=(0.85, 0.45, 0.35, 1)),
    "soft_large": TShirt("soft_large", spacing_m=0.0353, young_pa=6.0e4, rgba=(0.35, 0.7, 0.4, 1)),
    "stiff_small": TShirt("stiff_small", spacing_m=0.0313, young_pa=2.0e5, thickness_m=2.0e-3,
                          mass_kg=0.2, rgba=(0.25, 0.25, 0.3, 1)),
    "stiff_large": TShirt("stiff_large", spacing_m=0.0353, young_pa=2.0e5, thickness_m=2.0e-3,
                          mass_kg=0.22, rgba=(0.8, 0.75, 0.3, 1)),
}


@dataclass
class ShirtMesh:
    points: np.ndarray  # (n, 3) world positions
    triangles: np.ndarray  # (m, 3)
    index: dict[tuple, int]  # ("s"|"f"|"b", column, row) -> vertex

    def vertex(self, column: int, row: int, layer: str = "s") -> int:
        return self.index[("s", column, row)] if ("s", column, row) in self.index else self.index[(layer, column, row)]

    def layer_of(self) -> np.ndarray:
        """-1 front, +1 back, 0 seam, per vertex."""
        out = np.zeros(len(self.points), int)
        for (layer, _, _), i in self.index.items():
            out[i] = {"f": -1, "b": 1, "s": 0}[layer]
        return out

    def neckline(self, shirt: TShirt) -> list[int]:
        """The collar loop: the front neck edge (scooped ``front_scoop`` rows down) left to right,
        then the back neck edge right to left."""
        a, b, k = shirt.neck[0], shirt.neck[1], shirt.front_scoop
        front = ([self.vertex(a, r, "f") for r in range(0, k)] + [self.vertex(c, k, "f") for c in range(a, b + 1)]
                 + [self.vertex(b, r, "f") for r in range(k - 1, -1, -1)])
        return front + [self.vertex(c, 0, "b") for c in range(b - 1, a, -1)]


def shirt_mesh(shirt: TShirt, hanger: Hanger) -> ShirtMesh:
    """Both layers flat in the hanger plane, shoulders draped on the arms, centred on the hook."""
    nx, nz, s = shirt.columns, shirt.rows, shirt.spacing_m
    x0 = hanger.centre[0] - 0.5 * (nx - 1) * s
    index: dict[tuple, int] = {}
    pts: list[tuple[float, float, float]] = []

    def missing(layer: str, ix: int, iz: int) -> bool:  # cut out by the front neckline's scoop
        return layer == "f" and shirt.neck[0] < ix < shirt.neck[1] and iz < shirt.front_scoop

    def vid(layer: str, ix: int, iz: int) -> int:
        shared = ix in (0, nx - 1) or (iz == 0 and (ix <= shirt.neck[0] or ix >= shirt.neck[1]))
        key = ("s", ix, iz) if shared else (layer, ix, iz)
        if key not in index:
            index[key] = len(pts)
            x = x0 + ix * s
            y = 0.0 if shared else (-1 if layer == "f" else 1) * shirt.layer_gap_m
            pts.append((x, y, hanger.surface_z(x) + 0.0025 - iz * s))
        return index[key]

    tris = []
    for layer in "fb":
        for ix in range(nx - 1):
            for iz in range(nz - 1):
                if any(missing(layer, i, j) for i, j in ((ix, iz), (ix + 1, iz), (ix, iz + 1), (ix + 1, iz + 1))):
                    continue
                a, b, c, d = vid(layer, ix, iz), vid(layer, ix + 1, iz), vid(layer, ix, iz + 1), vid(layer, ix + 1, iz + 1)
                # outward normals: front faces -y, back faces +y
                tris += [(a, c, b), (b, c, d)] if layer == "f" else [(a, b, c), (b, d, c)]
    return ShirtMesh(np.array(pts), np.array(tris), index)


def clamped_vertices(shirt: TShirt, mesh: ShirtMesh) -> list[int]:
    """The right neckline end and the right shoulder seam: held on the hanger by the other hand."""
    return [mesh.vertex(c, 0) for c in range(shirt.neck[1], shirt.columns)]


def scene_xml(shirt: TShirt, hanger: Hanger = Hanger()) -> str:
    mesh = shirt_mesh(shirt, hanger)
    cx, cy, cz = hanger.centre
    hw, dz, r = hanger.half_width_m, hanger.drop_m, hanger.radius_m
    pts = " ".join(f"{v:.5f}" for v in mesh.points.ravel())
    tris = " ".join(str(i) for i in mesh.triangles.ravel())
    clamps = "\n".join(f'    <connect name="clamp_{i}" body1="shirt_{i}" body2="world" anchor="0 0 0" solref="0.008 1"/>'
                       for i in clamped_vertices(shirt, mesh))
    rgba = " ".join(f"{c:g}" for c in shirt.rgba)
    locks = "\n".join(f'    <connect name="grasp_lock_{k}" body1="kinova_gen3_2f140/left_finger" body2="shirt_0" anchor="0 0 0" '
                      f'active="false"/>' for k in range(LOCK_VERTICES))
    return f"""<!-- Generated by `python -m vtbt.backends.mujoco.garments` (vtbt/backends/mujoco/garments.py):
     the T-shirt '{shirt.name}' ({shirt.columns}x{shirt.rows} x 2 layers, {shirt.spacing_m * 100:.2f} cm spacing,
     young x thickness {shirt.stiffness_n_per_m:g} N/m) half on a hanger; the arm mounts at arm_mount. -->
<mujoco model="tshirt_{shirt.name}">
  <option timestep="0.004" integrator="discrete" solver="CG" tolerance="1e-6" cone="elliptic" impratio="10"/>
  <visual><global offwidth="1280" offheight="960"/><quality shadowsize="0"/></visual>
  <custom><text name="shirt" data="{shirt.name}"/></custom>
  <worldbody>
    <light pos="0.6 -1.0 2.0" dir="0 0.5 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05" rgba="0.8 0.8 0.78 1"/>
    <!-- the arm on a pedestal in front of and left of the hanger, reaching the hanger plane sideways -->
    <geom name="pedestal" type="cylinder" pos="0.35 -0.4 0.05" size="0.08 0.05" rgba="0.3 0.3 0.32 1"/>
    <site name="arm_mount" pos="0.35 -0.4 0.1"/>
    <body name="hanger" pos="{cx} {cy} {cz}">
      <geom name="hanger_hook" type="capsule" fromto="0 0 0 0 0 0.08" size="0.005" rgba="0.6 0.6 0.62 1"/>
      <geom name="hanger_right" type="capsule" fromto="0 0 0 {hw} 0 {-dz}" size="{r}" friction="{hanger.friction} 0.01 0.001" rgba="0.6 0.6 0.62 1"/>
      <geom name="hanger_left" type="capsule" fromto="0 0 0 {-hw} 0 {-dz}" size="{r}" friction="{hanger.friction} 0.01 0.001" rgba="0.6 0.6 0.62 1"/>
      <body name="hanger_left_tip" pos="{-hw} 0 {-dz}"/>
      <body name="hanger_right_tip" pos="{hw} 0 {-dz}"/>
    </body>
    <!-- RealSense-like camera in front of the hanger (D435 colour at 640 x 480: fx = 615 px) -->
    <!-- two boards that keep the shirt flat while its start state is made: they collide with nothing
         (bit 2 only) until settle_start_state sets their conaffinity -->
    <geom name="board_front" type="box" pos="{cx} -0.04 0.4" size="0.6 0.02 0.4" contype="2" conaffinity="2" rgba="0 0 0 0"/>
    <geom name="board_back" type="box" pos="{cx} 0.04 0.4" size="0.6 0.02 0.4" contype="2" conaffinity="2" rgba="0 0 0 0"/>
    <camera name="front" pos="{cx - 0.1} -1.1 0.6" xyaxes="1 0 0 0 0.1 1" fovy="42.66"/>
    <flexcomp name="shirt" type="direct" dim="2" point="{pts}" element="{tris}" radius="0.002" mass="{shirt.mass_kg}" rgba="{rgba}">
      <!-- priority: the cloth's stiffer contact wins over the soft gel's, else a 10 N pinch pushes the pads through a 3 cm triangle -->
      <contact priority="1" condim="4" friction="{CLOTH_FRICTION} 0.01 0.001" selfcollide="{shirt.self_collide}" solref="0.004 1"/>
      <elasticity young="{shirt.young_pa:g}" poisson="0.3" thickness="{shirt.thickness_m:g}" elastic2d="both" damping="{shirt.damping:g}"/>
    </flexcomp>
  </worldbody>
  <equality>
{clamps}
{locks}
  </equality>
</mujoco>
"""


# -- the hanging station: scenes, setups and settled start states --------------------------------

ROBOT_REL = "../kinova_gen3_2f140"


def shirt_of(model: mujoco.MjModel) -> TShirt:
    """The shirt a composed hanging-station model carries (its ``<custom><text name="shirt">``)."""
    t = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, "shirt")
    if t < 0:
        raise ValueError("not a hanging-station model: no <custom><text name='shirt'>")
    raw = bytes(model.text_data[model.text_adr[t]: model.text_adr[t] + model.text_size[t] - 1])
    return SHIRTS[raw.decode()]


def setup_yaml(shirt: TShirt, scene_file: str) -> str:
    return f"""# Generated by `python -m vtbt.backends.mujoco.garments` (vtbt/backends/mujoco/garments.py).
name: tshirt_{shirt.name}
description: >
  The T-shirt paper's hanging station: a hanger held in space with its right half inside the
  '{shirt.name}' T-shirt ({shirt.stiffness_n_per_m:g} N/m, {shirt.spacing_m * 100:.2f} cm mesh), one Gen3 with
  the tactile gripper. episode.py restores the settled half-inserted state and jitters it per seed.
scene: {scene_file}
episode: episode.py
control_hz: 500
robots:
  - {{robot: {ROBOT_REL}, mount: arm_mount}}
parts:
  front: {{type: camera, camera: front, width: 640, height: 480}}
  cloth_lock: {{type: cloth_lock, flex: shirt, pads: [kinova_gen3_2f140/left_pad, kinova_gen3_2f140/right_pad],
               body: kinova_gen3_2f140/left_finger,
               equality: [{", ".join(f"grasp_lock_{k}" for k in range(LOCK_VERTICES))}], min_force_n: 0.1, check_hz: 500, release_gap_m: 0.004, max_gap_m: 0.015,
               radius_m: 0.012, slip_friction: {CLOTH_FRICTION},
               fingers: [kinova_gen3_2f140/left_finger, kinova_gen3_2f140/right_finger]}}
  episode: {{type: episode}}
  truth:
    type: truth
    flexes: [shirt]
    bodies: {{hanger: hanger, left_tip: hanger_left_tip, right_tip: hanger_right_tip, tcp: kinova_gen3_2f140/gripper_base}}
"""


class _Hand:
    """The other hand, while a start state is made: it holds a few cloth vertices and carries them
    along straight lines (their positions and velocities are set each step, as a grasp would)."""

    def __init__(self, backend, vertices: list[int]):
        m, d = backend.model, backend.data
        self.b = backend
        f = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_FLEX, "shirt")
        bodies = m.flex_vertbodyid[m.flex_vertadr[f] + np.asarray(vertices)]
        self.q = [int(m.jnt_qposadr[m.body_jntadr[b]]) for b in bodies]
        self.v = [int(m.jnt_dofadr[m.body_jntadr[b]]) for b in bodies]
        self.q0 = [d.qpos[q:q + 3].copy() for q in self.q]
        self.off = np.zeros(3)

    def move(self, delta: tuple[float, float, float], speed_m_s: float = 0.08) -> None:
        dt = self.b.model.opt.timestep
        start, delta = self.off.copy(), np.asarray(delta, float)
        n = max(1, int(np.linalg.norm(delta) / speed_m_s / dt))
        for k in range(1, n + 1):
            self.off = start + delta * k / n
            self.b.step()
            for q, v, q0 in zip(self.q, self.v, self.q0):
                self.b.data.qpos[q:q + 3] = q0 + self.off
                self.b.data.qvel[v:v + 3] = delta / (n * dt)


def cloth_dofs(model: mujoco.MjModel, flex: str = "shirt") -> np.ndarray:
    f = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_FLEX, flex)
    bodies = model.flex_vertbodyid[model.flex_vertadr[f]: model.flex_vertadr[f] + model.flex_vertnum[f]]
    return np.array([model.jnt_dofadr[model.body_jntadr[b]] + k for b in bodies for k in range(3)])


def settle_start_state(setup_path: str, shirt: TShirt, drag: float = 0.01, settle_s: float = 4.0) -> dict:
    """The half-inserted state, made physically: the shirt is draped on both arms between two
    boards that keep it flat; a hand takes the left shoulder (seam next to the neck), lifts it off
    the left arm over the tip (up, left past the tip with the collar stretched, down, back under
    the arm) and lets go; the boards go and the shirt comes to rest hanging from the right arm,
    under air-like drag on its vertices (flex vertices feel no fluid forces), then without it until
    at rest (``_at_rest``). Returns the arrays ``episode.py`` restores."""
    from .backend import MujocoBackend

    b = MujocoBackend(robot=setup_path)
    b.episode_module = None  # no start state to restore yet: that is what we are making
    b.start(0)
    m, d = b.model, b.data
    boards = [m.geom("board_front").id, m.geom("board_back").id]
    m.geom_conaffinity[boards] = 3  # a shirt hangs flat, not crumpled
    b.advance(1.0)
    mesh = shirt_mesh(shirt, Hanger())
    hand = _Hand(b, [mesh.vertex(c, 0) for c in range(1, shirt.neck[0] + 1)])
    s = shirt.spacing_m
    for delta in ((-0.6 * s, 0, 0.03), (-3.6 * s, 0, 0.0), (0, 0, -0.16), (1.8 * s, 0, 0.0)):
        hand.move(delta)
    b.advance(2.5)
    m.geom_conaffinity[boards] = 2
    dofs = cloth_dofs(m)
    damping = m.dof_damping[dofs].copy()
    m.dof_damping[dofs] = drag  # the swing dies down as it would in air
    b.advance(settle_s)
    m.dof_damping[dofs] = damping
    b.advance(0.1)
    return _at_rest(b, shirt.name)


REST_M = 0.003  # at rest: one more second moves 95 % of the cloth's vertices less than this (a stiff
REST_SHARE = 0.95  # shirt's loose corner can go on flapping 1-2 cm a second in its contacts)
MAX_REST_S = 30  # seconds of waiting for it before giving up


def cloth_moved(backend, seconds: float = 1.0, share: float = REST_SHARE, flex: str = "shirt") -> float:
    """How far ``share`` of the cloth's vertices move over ``seconds`` more of simulation (m): the
    rest test of a start state, as made and as shipped."""
    m, d = backend.model, backend.data
    f = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_FLEX, flex)
    verts = slice(m.flex_vertadr[f], m.flex_vertadr[f] + m.flex_vertnum[f])
    before = d.flexvert_xpos[verts].copy()
    backend.advance(seconds)
    return float(np.quantile(np.linalg.norm(d.flexvert_xpos[verts] - before, axis=1), share))


def _at_rest(backend, name: str) -> dict:
    """The state from which one more second moves REST_SHARE of the cloth's vertices less than
    REST_M, waited for a second at a time. Why: drag slows a soft shirt's collapse as much as its
    swing, so without this the soft shirts went on falling open after the start (soft small's
    vertices up to 8 cm in its first second) while the task searched them; the medium was
    already at rest (2 mm), and its start state is as before."""
    d = backend.data
    for _ in range(MAX_REST_S):
        state = {"qpos": d.qpos.copy(), "qvel": d.qvel.copy(), "time": np.array(d.time)}
        moved = cloth_moved(backend)
        if moved < REST_M:
            return state
    raise RuntimeError(f"shirt '{name}' did not come to rest in {MAX_REST_S} s: the last second moved "
                       f"{100 * (1 - REST_SHARE):.0f} % of its vertices {100 * moved:.1f} cm or more")


def _write_atomic(path: Path, data: bytes) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".")
    with os.fdopen(fd, "wb") as f:
        f.write(data)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def write_station(folder: Path, shirts: list[str]) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    for name in shirts:
        shirt = SHIRTS[name]
        scene_file = f"scene_{name}.xml"
        _write_atomic(folder / scene_file, scene_xml(shirt).encode())
        setup_file = folder / ("setup.yaml" if name == "medium" else f"{name}.yaml")
        _write_atomic(setup_file, setup_yaml(shirt, scene_file).encode())
        state = settle_start_state(str(setup_file), shirt)
        buf = io.BytesIO()
        np.savez_compressed(buf, **state)
        _write_atomic(folder / f"start_{name}.npz", buf.getvalue())
        print(f"{setup_file}: {len(shirt_mesh(shirt, Hanger()).points)} vertices, start state settled")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m vtbt.backends.mujoco.garments",
                                 description="write the T-shirt hanging station under robots/tshirt_hanging/")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parents[3] / "robots" / "tshirt_hanging"))
    ap.add_argument("--shirts", nargs="*", default=list(SHIRTS))
    ns = ap.parse_args(argv)
    write_station(Path(ns.out), ns.shirts)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
