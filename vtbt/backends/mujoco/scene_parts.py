"""Scene parts of a simulated station: rail hooks (latch), the cloth grasp lock, the seeded episode
randomiser and a ground-truth reader.

**Cloth grasp lock.** Pads pinching a 0.5 mm flex by friction alone drop a hanging gown once it is
lifted off its rail (the elastic cloth creeps out of the pinch), so the simulated grasp is a
``connect`` equality between the gripper's finger and the cloth vertex in the pinch. It is switched
on only while *both* pads of that gripper touch the cloth with at least ``min_force_n`` each
(contact forces from ``d.contact``), and off as soon as either pad loses the cloth (the gripper
opened). The lock is physics, not a skill's decision: skills close the gripper and read the pads.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import Any, Callable

import mujoco
import numpy as np

from ...errors import VtbtError
from ...robot.messages import ClothLockState, LatchState, TruthFrame
from .forces import connect_force, contact_force_on


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str, what: str, part: str) -> int:
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise VtbtError(f"part '{part}': the MuJoCo model has no {what} '{name}'")
    return i


def load_episode_module(path: str) -> Any:
    """The setup's episode file (``randomize(model, data, rng) -> dict``, optional ``labels(model)``)."""
    spec = importlib.util.spec_from_file_location(f"vtbt_episode_{Path(path).parent.name}", path)
    if spec is None or spec.loader is None:
        raise VtbtError(f"cannot load episode file {path}")
    mod = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(mod)
    except Exception as e:  # noqa: BLE001 - a broken user file, reported with its name
        raise VtbtError(f"episode file {path}: {type(e).__name__}: {e}") from None
    if not callable(getattr(mod, "randomize", None)):
        raise VtbtError(f"episode file {path} has no randomize(model, data, rng) function")
    return mod


class MujocoLatch:
    """Settings: ``equalities`` (names). ``release()`` switches them all off, ``engage()`` back on
    (only those that were on when the episode started)."""

    def __init__(self, name: str, settings: dict[str, Any], model: mujoco.MjModel, data: mujoco.MjData):
        self.name, self.model, self.data = name, model, data
        names = list(settings.get("equalities", []))
        if not names:
            raise VtbtError(f"latch part '{name}' lists no equalities")
        self.names = tuple(names)
        self.ids = np.array([_id(model, mujoco.mjtObj.mjOBJ_EQUALITY, n, "equality", name) for n in names])
        self.armed = data.eq_active[self.ids].copy()

    def arm(self) -> None:
        """Remember which equalities the episode engaged (called after the randomiser)."""
        self.armed = self.data.eq_active[self.ids].copy()

    def state(self) -> LatchState:
        return LatchState(self.data.time, self.names, tuple(bool(v) for v in self.data.eq_active[self.ids]))

    def release(self) -> None:
        self.data.eq_active[self.ids] = 0

    def engage(self) -> None:
        self.data.eq_active[self.ids] = self.armed


class MujocoClothLock:
    """Settings: ``flex``, ``pads`` (two geom names), ``body`` (the finger body that holds),
    ``equality`` (a connect equality with that body as body1, or a list of them: the vertices within
    ``radius_m`` (0.015) of the pinch, nearest first, one each), ``min_force_n`` (1.0),
    ``check_hz`` (100): how often the pads' contacts are examined, ``release_gap_m`` (unset): if
    given, a held lock lets go only once the pads are this much further apart than when it engaged
    (the gripper opened), so a cloth whose contacts flicker under load is not dropped;
    ``slip_friction`` (unset: the pinch holds any pull) with ``fingers`` (the two finger actuators):
    the pinch holds by Coulomb friction - a held cloth pulling along the pads' faces harder than
    this coefficient times the fingers' squeeze on both faces (2 x the grip force) slips out of the
    fingers (the lock lets go), so a firmer grip carries more; ``max_gap_m`` (unset):
    no pinch while the pads' centres are further apart than this (open fingers inside a garment
    touch both its layers); ``solref``/``solimp`` (two timesteps, critically damped; 0.99 0.999
    0.001): the equalities' softness, set here because MuJoCo's default connect is soft in
    proportion to the vertex's tiny mass - a held shirt patch pulled with 5 N stretched 8 cm away
    from the pads, where this keeps it within a millimetre."""

    def __init__(self, name: str, settings: dict[str, Any], model: mujoco.MjModel, data: mujoco.MjData):
        self.name, self.model, self.data = name, model, data
        m = model
        try:
            flex = settings["flex"]
            pads = list(settings["pads"])
            body = settings["body"]
            eqs = settings["equality"]
        except KeyError as e:
            raise VtbtError(f"cloth_lock part '{name}' needs '{e.args[0]}:'") from None
        if len(pads) != 2:
            raise VtbtError(f"cloth_lock part '{name}': 'pads' must name two geoms")
        self.flex = _id(m, mujoco.mjtObj.mjOBJ_FLEX, flex, "flex", name)
        self.pads = [_id(m, mujoco.mjtObj.mjOBJ_GEOM, p, "geom", name) for p in pads]
        self.body = _id(m, mujoco.mjtObj.mjOBJ_BODY, body, "body", name)
        self.eqs = []
        for eq in [eqs] if isinstance(eqs, str) else list(eqs):
            e = _id(m, mujoco.mjtObj.mjOBJ_EQUALITY, eq, "equality", name)
            if m.eq_type[e] != mujoco.mjtEq.mjEQ_CONNECT or m.eq_obj1id[e] != self.body:
                raise VtbtError(f"cloth_lock part '{name}': equality '{eq}' must be a connect with body1 '{body}'")
            self.eqs.append(e)
        solref = [float(v) for v in settings.get("solref", [2 * m.opt.timestep, 1.0])]
        solimp = [float(v) for v in settings.get("solimp", [0.99, 0.999, 0.001])]
        if len(solref) != 2 or len(solimp) != 3:
            raise VtbtError(f"cloth_lock part '{name}': 'solref' takes 2 numbers and 'solimp' 3")
        for e in self.eqs:
            m.eq_solref[e] = solref
            m.eq_solimp[e, :3] = solimp
        self.radius_m = float(settings.get("radius_m", 0.015))
        self.min_force_n = float(settings.get("min_force_n", 1.0))
        gap = settings.get("release_gap_m")
        self.release_gap_m = None if gap is None else float(gap)
        mu = settings.get("slip_friction")
        self.slip_friction = None if mu is None else float(mu)
        if mu is not None:
            fingers = list(settings.get("fingers", []))
            if len(fingers) != 2:
                raise VtbtError(f"cloth_lock part '{name}': 'slip_friction' needs 'fingers:', the two finger actuators")
            self.fingers = [_id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f, "actuator", name) for f in fingers]
        wide = settings.get("max_gap_m")
        self.max_gap_m = None if wide is None else float(wide)
        self.slipped = False
        self.gap_at_lock = self.grip_peak = 0.0
        self.every = max(1, round(1.0 / (float(settings.get("check_hz", 100.0)) * m.opt.timestep)))
        self.v0 = m.flex_vertadr[self.flex]
        self.vert_body = m.flex_vertbodyid[self.v0: self.v0 + m.flex_vertnum[self.flex]]
        self.reset()

    def reset(self) -> None:
        self.data.eq_active[self.eqs] = 0
        self.vertex, self.force, self.n = -1, 0.0, 0
        self.slipped = False

    def carried_n(self, on_pads: np.ndarray) -> float:
        """The pull the held cloth puts on the fingers along the pads' faces (N): the load the
        pinch's friction must bear: what the equalities and the pads' contacts (``on_pads``) bear
        together, since the equalities also hold the held vertices against the pads' own contact
        forces on them. Across the pads they take up part of the squeeze: left out."""
        d = self.data
        across = d.geom_xpos[self.pads[1]] - d.geom_xpos[self.pads[0]]
        n = across / max(float(np.linalg.norm(across)), 1e-9)
        total = connect_force(d, self.eqs) + on_pads
        return float(np.linalg.norm(total - (total @ n) * n))

    def grip_n(self) -> float:
        """The fingers' closing force (N, the mean of the two; 0 while they open): the pinch's
        normal force on each face of the cloth."""
        return max(0.0, -float(np.mean(self.data.actuator_force[self.fingers])))

    def pinch(self) -> tuple[float, np.ndarray | None]:
        """(smaller pad normal force on this flex, mean contact point) over the current contacts."""
        normals, _, p = self._pad_contacts()
        return min(normals), p

    def _pad_contacts(self) -> tuple[list[float], np.ndarray, np.ndarray | None]:
        """(each pad's normal force on this flex, the force the flex puts on the pads (world),
        mean contact point) over the current contacts."""
        m, d = self.model, self.data
        normals = [0.0, 0.0]
        on_pads = np.zeros(3)
        pts: list[np.ndarray] = []
        if d.ncon == 0:
            return normals, on_pads, None
        con = d.contact  # judged 500 times a second: the contacts are sifted as arrays, in their order
        geom, pos = con.geom, con.pos
        on_flex = np.flatnonzero((con.flex == self.flex).any(axis=1))
        for i in on_flex[np.isin(geom[on_flex], self.pads).any(axis=1)]:
            for k, pad in enumerate(self.pads):
                if geom[i, 0] == pad or geom[i, 1] == pad:
                    fn, fw = contact_force_on(m, d, i, pad)
                    normals[k] += fn
                    on_pads += fw
                    pts.append(pos[i].copy())
        return normals, on_pads, (np.mean(pts, axis=0) if pts else None)

    def after_step(self, t: float) -> None:
        """Judged on the step's solved contact forces (the backend calls it after ``mj_step2``)."""
        self.n += 1
        if self.n % self.every:
            return
        d = self.data
        pads, on_pads, p = self._pad_contacts()
        self.force = min(pads)
        if self.vertex >= 0:
            if self.release_gap_m is not None:  # released when the fingers open, not on a contact flicker
                opened = self._pad_gap() > self.gap_at_lock + self.release_gap_m
            else:
                opened = self.force <= 0.0  # a pad left the cloth: the gripper opened
            slipped = False
            if self.slip_friction is not None:
                grip = self.grip_n()
                self.grip_peak = max(self.grip_peak, grip)
                # fingers loosened to under half their grip are opening: the gap judges that release
                slipped = (not opened and grip >= 0.5 * self.grip_peak
                           and self.carried_n(on_pads) > self.slip_friction * 2.0 * grip)
            if opened or slipped:
                d.eq_active[self.eqs] = 0
                self.vertex = -1
                self.slipped = slipped
            return
        if self.slipped and self._pad_gap() > self.gap_at_lock + (self.release_gap_m or 0.004):
            self.slipped = False  # the fingers opened after the slip: the next pinch may hold again
        if self.force < self.min_force_n or p is None or self.slipped:
            return  # a cloth that slipped out is not caught again until the fingers reopen
        if self.max_gap_m is not None and self._pad_gap() > self.max_gap_m:
            return  # open fingers brushing two layers of a garment are no pinch
        P = d.flexvert_xpos[self.v0: self.v0 + len(self.vert_body)]
        dist = np.linalg.norm(P - p, axis=1)
        order = np.argsort(dist)
        # the nearest vertex, then (one equality each) the others in the pinch: a load spread over
        # the pinched patch, not hung on one vertex that the elastic cloth lets stretch away
        held = [int(order[0])] + [int(v) for v in order[1:len(self.eqs)] if dist[v] <= self.radius_m]
        m = self.model
        R, x = d.xmat[self.body].reshape(3, 3), d.xpos[self.body]
        for e, v in zip(self.eqs, held):
            m.eq_obj2id[e] = self.vert_body[v]
            m.eq_data[e, 0:3] = R.T @ (P[v] - x)  # anchor in the finger frame, where the vertex is now
            m.eq_data[e, 3:6] = 0.0  # the vertex body's origin
            d.eq_active[e] = 1
        self.vertex = held[0]
        self.gap_at_lock = self._pad_gap()
        self.grip_peak = 0.0

    def _pad_gap(self) -> float:
        return float(np.linalg.norm(self.data.geom_xpos[self.pads[0]] - self.data.geom_xpos[self.pads[1]]))

    def state(self) -> ClothLockState:
        return ClothLockState(self.data.time, self.vertex >= 0, self.vertex, self.force, self.slipped)


class MujocoEpisode:
    """``reset(seed)``: a new seeded episode in place (the backend's randomiser hook)."""

    def __init__(self, name: str, reset: Callable[[int], dict]):
        self.name = name
        self._reset = reset

    def reset(self, seed: int) -> dict:
        return self._reset(int(seed))


class MujocoTruth:
    """Settings: ``bodies`` (label -> body name), ``flexes`` (names). Labels of cloth vertices
    come from the episode file's ``labels(model)``; ``episode`` is what the randomiser returned."""

    def __init__(self, name: str, settings: dict[str, Any], model: mujoco.MjModel, data: mujoco.MjData,
                 labels: dict[str, np.ndarray], episode: Callable[[], dict]):
        self.name, self.model, self.data = name, model, data
        self.bodies = {k: _id(model, mujoco.mjtObj.mjOBJ_BODY, b, "body", name)
                       for k, b in dict(settings.get("bodies", {})).items()}
        self.flexes = {f: _id(model, mujoco.mjtObj.mjOBJ_FLEX, f, "flex", name) for f in settings.get("flexes", [])}
        self.labels = labels
        self._episode = episode

    def read(self) -> TruthFrame:
        m, d = self.model, self.data
        verts = {f: d.flexvert_xpos[m.flex_vertadr[i]: m.flex_vertadr[i] + m.flex_vertnum[i]].copy()
                 for f, i in self.flexes.items()}
        return TruthFrame(d.time, {k: d.xpos[i].copy() for k, i in self.bodies.items()}, verts,
                          {k: np.asarray(v).copy() for k, v in self.labels.items()}, dict(self._episode()))
