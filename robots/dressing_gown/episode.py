"""Seeded episodes of the dressing scene: what varies, and the gown's labelled regions.

The MuJoCo backend calls ``randomize(model, data, rng)`` at the start of every run (``--seed``) and
whenever the scene's ``episode`` part is reset; ``labels(model)`` names the gown's regions for the
ground-truth reader and the camera's region masks.

Gown grid (scene.xml): 20 columns (ix, along the collar) x 27 rows (iy, 26 = top), vertex
``ix * 27 + iy``. Varied per episode:

- hang: which end of the collar is clipped (ix 0 or 19 side), the inner clip 5-11 columns in, the
  rail position of the clips and the slack between them; the rest of the collar drapes free;
- fold-over: with probability 0.5 the lower free corner is folded up over the gown (it hides the
  corner, as in the paper's set-up) - a rigid reflection of those vertices 1 cm in front;
- a little out-of-plane waviness and in-plane tilt (the settle turns them into folds);
- gown colour (hospital blues/greens/greys and random hues), light intensities and directions,
  the camera's pose by a few millimetres / tenths of a degree (calibration error);
- the mannequin's right arm (shoulder flexion/abduction, elbow flexion) and head.

Nothing is settled here: the caller lets physics run (the tree's first wait, or the collector).
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

NX, NY, SPACING = 20, 27, 0.035
RAIL_X, CLIP_Z = 0.42, 1.15


def vid(ix: int, iy: int) -> int:
    return ix * NY + iy


def labels(model: mujoco.MjModel | None = None) -> dict[str, np.ndarray]:
    """Gown regions by vertex id: collar = top three rows; the two back-opening edges = two
    columns each below the collar; corners = the bottom vertex of each edge."""
    collar = [vid(ix, iy) for ix in range(NX) for iy in range(NY - 3, NY)]
    edge_low = [vid(ix, iy) for ix in (0, 1) for iy in range(0, NY - 2)]
    edge_high = [vid(ix, iy) for ix in (NX - 2, NX - 1) for iy in range(0, NY - 2)]
    return {"collar": np.array(collar), "edge_low": np.array(edge_low), "edge_high": np.array(edge_high),
            "corner_low": np.array([vid(0, 0)]), "corner_high": np.array([vid(NX - 1, 0)])}


def _jid(model: mujoco.MjModel, name: str) -> int:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)


def _pose_mannequin(model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> dict[str, float]:
    pose = {"left_hip_Z": 1.57, "right_hip_Z": 1.57, "left_knee_Z": 1.57, "right_knee_Z": 1.57,
            "right_shoulder_Z": rng.uniform(0.0, 1.3), "right_shoulder_X": rng.uniform(0.1, 0.9),
            "right_elbow_Z": rng.uniform(0.0, 1.4), "left_shoulder_Z": rng.uniform(0.0, 0.4),
            "left_elbow_Z": rng.uniform(0.3, 1.2), "middle_cervical_Z": rng.uniform(-0.2, 0.3)}
    for j in range(model.njnt):
        name = model.joint(j).name
        if not name.startswith("user_"):
            continue
        q = pose.get(name[len("user_"):], 0.0)
        lo, hi = model.jnt_range[j]
        q = float(np.clip(q, lo, hi)) if model.jnt_limited[j] else q
        a, v = model.jnt_qposadr[j], model.jnt_dofadr[j]
        data.qpos[a] = q
        model.qpos_spring[a] = q
        model.jnt_stiffness[j] = 500.0  # a mannequin: held at its pose
        model.dof_damping[v] = 20.0
    for g in range(model.ngeom):  # visual only: the user is not touched in this stage
        if model.body(model.geom_bodyid[g]).name.startswith("user_"):
            model.geom_contype[g] = model.geom_conaffinity[g] = 0
            model.geom_rgba[g] = [0.85, 0.72, 0.62, 1.0]
    return {k: round(float(v), 4) for k, v in pose.items()}


def randomize(model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> dict[str, Any]:
    fid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_FLEX, "gown")
    v0, nv = model.flex_vertadr[fid], model.flex_vertnum[fid]
    # -- colour and light
    if rng.random() < 0.6:
        base = np.array([[0.45, 0.65, 0.85], [0.5, 0.75, 0.65], [0.75, 0.78, 0.8], [0.35, 0.5, 0.75]])
        rgb = base[rng.integers(len(base))] + rng.normal(0, 0.06, 3)
    else:
        rgb = rng.uniform(0.15, 0.95, 3)
    model.flex_rgba[fid, :3] = np.clip(rgb, 0.05, 1.0)
    for i in range(model.nlight):
        model.light_diffuse[i] = rng.uniform(0.2, 0.75) * np.ones(3) * rng.uniform(0.9, 1.1, 3)
        d = model.light_dir[i] + rng.normal(0, 0.25, 3)
        model.light_dir[i] = d / np.linalg.norm(d)
    model.vis.headlight.ambient[:] = rng.uniform(0.2, 0.45)
    cam = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "front")
    if not hasattr(model, "_vtbt_cam0"):
        pass
    # -- hang: clip the collar at one end
    end = int(rng.integers(2))  # 0: ix 0 side clipped, 1: ix 19 side
    k = int(rng.integers(5, 12))
    outer, inner = (0, k) if end == 0 else (NX - 1, NX - 1 - k)
    sgn = 1.0 if end == 0 else -1.0  # +y is toward the gown's free side when the ix 0 end is clipped
    y_outer = rng.uniform(-0.22, -0.1) if end == 0 else rng.uniform(0.1, 0.22)
    span = k * SPACING * rng.uniform(0.92, 1.0)
    y_inner = y_outer + sgn * span
    # in-plane: columns hang from the collar; the free part of the collar droops at angle phi
    phi = np.radians(rng.uniform(50, 80))
    P = np.zeros((NX, NY, 3))
    for ix in range(NX):
        s = (ix - outer) * sgn * SPACING  # arc length along the collar from the outer clip
        if abs(ix - outer) <= k:
            top = np.array([RAIL_X, y_outer + sgn * abs(s) * span / (k * SPACING), CLIP_Z])
        else:
            r = (abs(ix - outer) - k) * SPACING
            top = np.array([RAIL_X, y_inner + sgn * r * np.cos(phi), CLIP_Z - r * np.sin(phi)])
        for iy in range(NY):
            P[ix, iy] = top - np.array([0, 0, (NY - 1 - iy) * SPACING])
    # waviness toward/away from the camera
    a1, a2 = rng.normal(0, 0.02, 2)
    w1, w2 = rng.uniform(4, 12, 2)
    iy_g, ix_g = np.meshgrid(np.arange(NY), np.arange(NX))
    P[..., 0] += a1 * np.sin(ix_g / NX * w1 + rng.uniform(0, 6)) + a2 * np.sin(iy_g / NY * w2 + rng.uniform(0, 6))
    fold = bool(rng.random() < 0.5)
    fold_rows = int(rng.integers(4, 10)) if fold else 0
    if fold:  # bottom rows folded up in front (toward the robot, -x)
        for iy in range(fold_rows):
            P[:, iy, 2] = P[:, fold_rows, 2] + (fold_rows - iy) * SPACING * 0.96
            P[:, iy, 0] = P[:, fold_rows, 0] - 0.012
    X = P.reshape(NX * NY, 3)  # id = ix * NY + iy
    # flex vertex bodies carry 3 slide joints: qpos is the displacement from the grid's reference
    for i in range(nv):
        b = model.flex_vertbodyid[v0 + i]
        ja = model.body_jntadr[b]
        ref = data.xpos[b] - data.qpos[model.jnt_qposadr[ja]: model.jnt_qposadr[ja] + 3] if False else None
        a = model.jnt_qposadr[ja]
        data.qpos[a: a + 3] = X[i] - model.body_pos[b]
        data.qvel[model.jnt_dofadr[ja]: model.jnt_dofadr[ja] + 3] = 0.0
    # hooks: exactly the two clips engaged, anchored at their rail points
    hooks = {}
    for e in range(model.neq):
        name = model.eq(e).name
        if name.startswith("hook_"):
            ix = int(name.split("_")[1])
            on = ix in (outer, inner)
            data.eq_active[e] = int(on)
            if on:
                y = y_outer if ix == outer else y_inner
                model.eq_data[e, 0:3] = 0.0
                model.eq_data[e, 3:6] = [RAIL_X, y, CLIP_Z]
                hooks[ix] = round(float(y), 4)
    for n, y in (("clip_0", y_outer), ("clip_1", y_inner)):
        b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, n)
        data.mocap_pos[model.body_mocapid[b]] = [RAIL_X, y, CLIP_Z]
    arm = _pose_mannequin(model, data, rng)
    return {"clipped_end": "low" if end == 0 else "high", "hook_columns": [outer, inner],
            "hook_y": [round(float(y_outer), 4), round(float(y_inner), 4)], "fold_rows": fold_rows,
            "gown_rgb": [round(float(c), 3) for c in model.flex_rgba[fid, :3]], "user_pose": arm,
            "camera": int(cam)}
