"""Compose a MuJoCo model from a task scene and the robots mounted in it (one source of truth).

Each robot's robot-only MJCF is attached at its mount (a scene site) with its name prefix, so the
same file Pinocchio loads is what MuJoCo simulates. The control rate sets the physics timestep.
"""

from __future__ import annotations

import mujoco

from ...errors import VtbtError
from ...robot.config import Mount, SetupConfig

EMPTY_SCENE = """
<mujoco model="floor">
  <option timestep="0.002" integrator="implicitfast"/>
  <visual><global offwidth="1280" offheight="960"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.8 0.8 0.8 1"/>
  </worldbody>
</mujoco>
"""


def mjcf_prefix(m: Mount) -> str:
    """Prefix of a mounted robot's MJCF names: its part prefix, or its robot name."""
    return m.prefix or f"{m.robot.name}/"


def compose(setup: SetupConfig) -> mujoco.MjModel:
    try:
        spec = mujoco.MjSpec.from_file(setup.scene) if setup.scene else mujoco.MjSpec.from_string(EMPTY_SCENE)
    except ValueError as e:
        raise VtbtError(f"MuJoCo cannot load scene {setup.scene}: {e}") from None
    spec.option.timestep = 1.0 / setup.control_hz
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    for m in setup.mounts:
        try:
            rspec = mujoco.MjSpec.from_file(m.robot.mjcf)
        except ValueError as e:
            raise VtbtError(f"MuJoCo cannot load robot {m.robot.mjcf}: {e}") from None
        root = rspec.worldbody.first_body()
        if m.mount:
            site = spec.site(m.mount)
            if site is None:
                raise VtbtError(f"{setup.path}: scene has no site '{m.mount}' to mount {m.robot.name} on")
            site.attach_body(root, mjcf_prefix(m), "")
        else:
            spec.worldbody.add_frame().attach_body(root, mjcf_prefix(m), "")
    try:
        return spec.compile()
    except ValueError as e:
        raise VtbtError(f"MuJoCo cannot compile setup {setup.name}: {e}") from None
