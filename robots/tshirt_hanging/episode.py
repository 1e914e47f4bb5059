"""Each seeded episode of the hanging station: the settled half-inserted start state of this
setup's shirt (``start_<shirt>.npz``, written with the scene by
``python -m vtbt.backends.mujoco.garments``), with the cloth nudged by a random velocity field and
left to settle briefly, so no two seeds start from the same drape."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

HERE = Path(__file__).resolve().parent


def _start_file(model: mujoco.MjModel) -> Path:
    from vtbt.backends.mujoco.garments import shirt_of

    return HERE / f"start_{shirt_of(model).name}.npz"


def labels(model: mujoco.MjModel) -> dict[str, np.ndarray]:
    from vtbt.backends.mujoco.garments import SHIRTS, Hanger, shirt_mesh

    shirt = SHIRTS[_start_file(model).stem.removeprefix("start_")]
    mesh = shirt_mesh(shirt, Hanger())
    return {"neckline": np.array(mesh.neckline(shirt)), "faces": mesh.triangles, "layer": mesh.layer_of()}


def randomize(model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> dict:
    path = _start_file(model)
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: run `python -m vtbt.backends.mujoco.garments`")
    s = np.load(path)
    if s["qpos"].shape != (model.nq,):
        raise ValueError(f"{path} was made for another model (nq {s['qpos'].shape[0]} vs {model.nq}): regenerate it")
    data.qpos[:] = s["qpos"]
    data.qvel[:] = 0.0
    f = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_FLEX, "shirt")
    v0, n = model.flex_vertadr[f], model.flex_vertnum[f]
    kick = (rng.normal(0.0, 0.03, 3) + rng.normal(0.0, 0.005, (n, 3))) * [1.0, 0.0, 1.0]  # in the hanger plane  # m/s: a shared swing plus noise
    cloth = np.zeros(model.nv, bool)
    for i, b in enumerate(model.flex_vertbodyid[v0:v0 + n]):
        adr = model.jnt_dofadr[model.body_jntadr[b]]
        data.qvel[adr:adr + 3] = kick[i]
        cloth[adr:adr + 3] = True
    robot_q = ~cloth[:model.nq] if model.nq == model.nv else None
    q_robot = data.qpos.copy()
    mujoco.mj_forward(model, data)
    for _ in range(int(0.4 / model.opt.timestep)):  # the nudge dies down; the robot is held where it is
        mujoco.mj_step(model, data)
        if robot_q is not None:
            data.qpos[robot_q] = q_robot[robot_q]
        data.qvel[~cloth] = 0.0
    mujoco.mj_forward(model, data)
    data.time = 0.0
    return {"shirt": path.stem.removeprefix("start_"), "kick_m_s": np.round(kick, 3).tolist()}
