"""Each seeded episode of the hanging station: the settled half-inserted start state of this
setup's shirt (``start_<shirt>.npz``, written with the scene by
``python -m vtbt.backends.mujoco.garments``), with the cloth nudged by a random velocity field and
left to swing for a moment, then to settle under air-like drag: no two seeds start from the same
drape and none starts swinging."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

HERE = Path(__file__).resolve().parent
SWING_S = 0.4  # s the nudged shirt swings freely
SETTLE_S = 0.6  # s it then settles under drag, so no seed starts swinging
DRAG = 0.01  # N s/m per cloth vertex while it settles (flex vertices feel no fluid forces)
HOLD_SHIFT_M = 0.015  # the clamp's random slide along the right arm, +- m
ARM_DIRECTION = np.array([0.959, 0.0, -0.282])  # the right arm, centre to tip (0.17 across, 0.05 down)
_CLAMPS: dict[int, np.ndarray] = {}  # each model's clamp anchors as compiled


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
    # the other hand holds the shirt a little differently each time: the clamp slides along the arm
    clamps = [e for e in range(model.neq) if (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_EQUALITY, e) or "").startswith("clamp_")]
    held = _CLAMPS.setdefault(id(model), model.eq_data[clamps, 3:6].copy())
    along = rng.uniform(-HOLD_SHIFT_M, HOLD_SHIFT_M)
    model.eq_data[clamps, 3:6] = held + along * ARM_DIRECTION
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
    damping = model.dof_damping[cloth].copy()
    mujoco.mj_forward(model, data)
    for k in range(int((SWING_S + SETTLE_S) / model.opt.timestep)):  # the robot is held where it is
        if k == int(SWING_S / model.opt.timestep):
            model.dof_damping[cloth] = DRAG  # then the swing dies down
        mujoco.mj_step(model, data)
        if robot_q is not None:
            data.qpos[robot_q] = q_robot[robot_q]
        data.qvel[~cloth] = 0.0
    model.dof_damping[cloth] = damping
    mujoco.mj_forward(model, data)
    data.time = 0.0
    return {"shirt": path.stem.removeprefix("start_"), "kick_m_s": np.round(kick, 3).tolist(),
            "hold_shift_m": round(float(along), 4)}
