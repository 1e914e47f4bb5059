"""Forces read off MuJoCo's solved step, with its sign conventions kept in one place: the tactile
pads and the cloth lock both weigh what a held cloth puts on the fingers."""

from __future__ import annotations

import mujoco
import numpy as np


def contact_force_on(model: mujoco.MjModel, data: mujoco.MjData, i: int, geom: int) -> tuple[float, np.ndarray]:
    """(normal force, force on ``geom``, world) of contact ``i``: MuJoCo's contact frame force
    acts on the contact's second geom, and on its first negated."""
    f6 = np.zeros(6)
    mujoco.mj_contactForce(model, data, int(i), f6)
    fw = data.contact.frame[i].reshape(3, 3).T @ f6[:3]
    return abs(float(f6[0])), (fw if data.contact.geom[i, 1] == geom else -fw)


def connect_force(data: mujoco.MjData, eqs) -> np.ndarray:
    """Force (world) the active connect equalities among ``eqs`` put on their body1: MuJoCo
    applies a connect's ``efc_force`` to body1 as it is and to body2 negated."""
    rows = data.efc_type[:data.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    ids = data.efc_id[:data.nefc]
    out = np.zeros(3)
    for e in eqs:
        if data.eq_active[e]:
            f = data.efc_force[:data.nefc][rows & (ids == e)]
            if f.size == 3:
                out += f
    return out
