"""Lockstep MuJoCo simulation that owns the robot's clock.

The clock is ``MjData.time``: a tick of period ``dt`` steps physics ``round(dt / timestep)``
times, so runs are reproducible under a seed and independent of the host's speed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from ...errors import VtbtError
from ..base import Backend, register_backend

# Used when no scene is given: a floor and a block, so a run exercises real stepping.
DEFAULT_SCENE = """
<mujoco model="vtbt_default">
  <option timestep="0.002"/>
  <worldbody>
    <light pos="0 0 3"/>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="block" pos="0 0 0.3">
      <freejoint/>
      <geom type="box" size="0.025 0.025 0.025" mass="0.1"/>
    </body>
  </worldbody>
</mujoco>
"""


class _DataClock:
    def __init__(self, data: mujoco.MjData):
        self.data = data

    def now_s(self) -> float:
        return self.data.time


@register_backend("mujoco")
class MujocoBackend(Backend):
    """Args: scene: path to an MJCF file (default: a floor and a block)."""

    def __init__(self, scene: str | None = None, **_: Any) -> None:
        super().__init__()
        try:
            if scene is None:
                self.model = mujoco.MjModel.from_xml_string(DEFAULT_SCENE)
            else:
                if not Path(scene).is_file():
                    raise VtbtError(f"scene file not found: {scene}")
                self.model = mujoco.MjModel.from_xml_path(str(scene))
        except ValueError as e:  # MuJoCo's compile errors
            raise VtbtError(f"MuJoCo cannot load scene {scene or '(default)'}: {e}") from None
        self.data = mujoco.MjData(self.model)
        self.clock = _DataClock(self.data)
        self.scene = scene

    def start(self, seed: int | None) -> None:
        mujoco.mj_resetData(self.model, self.data)
        self.rng = np.random.default_rng(seed)
        mujoco.mj_forward(self.model, self.data)

    def advance(self, dt_s: float) -> None:
        n = max(1, round(dt_s / self.model.opt.timestep))
        for _ in range(n):
            mujoco.mj_step(self.model, self.data)

    def stop_motion(self) -> None:
        self.data.ctrl[:] = 0.0

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "lockstep": True, "scene": self.scene or "default",
                "timestep_s": self.model.opt.timestep}
