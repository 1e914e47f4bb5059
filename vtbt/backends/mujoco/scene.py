"""Compose a MuJoCo model from a task scene and the robots mounted in it (one source of truth).

Each robot's robot-only MJCF is attached at its mount (a scene site) with its name prefix, so the
same file Pinocchio loads is what MuJoCo simulates. The control rate sets the physics timestep.
"""

from __future__ import annotations

import re
from pathlib import Path

import mujoco

from ...errors import VtbtError
from ...robot.config import ArmConfig, GripperConfig, Mount, RobotConfig, SetupConfig, resolve_package_uri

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


def _urdf_spec(robot: RobotConfig) -> mujoco.MjSpec:
    """A user's URDF as MuJoCo sees it: package:// meshes resolved, fixed links kept as bodies
    (so every URDF frame exists on both sides), collision meshes only, and one torque motor per
    arm/gripper joint (URDFs carry no actuators)."""
    text = Path(robot.mjcf).read_text(encoding="utf-8")

    def sub(match: re.Match) -> str:
        found = resolve_package_uri(match.group(0))
        if found is None:
            raise VtbtError(f"{robot.mjcf}: cannot resolve {match.group(0)} (set VTBT_PACKAGE_PATH)")
        return found

    text = re.sub(r"package://[^\"'\s<>]+", sub, text)
    discard = "false" if robot.keep_visual else "true"
    text = re.sub(r"(<robot\b[^>]*>)", r'\1<mujoco><compiler discardvisual="' + discard + r'" fusestatic="false" '
                  r'strippath="false" boundmass="1e-6" boundinertia="1e-9"/></mujoco>', text, count=1)
    spec = mujoco.MjSpec.from_string(text)
    for part in robot.parts.values():
        if isinstance(part, ArmConfig):
            for j, a, eff in zip(part.joints, part.actuators, part.effort):
                spec.add_actuator(name=a, target=j, trntype=mujoco.mjtTrn.mjTRN_JOINT, ctrlrange=[-eff, eff],
                                  ctrllimited=True)
        elif isinstance(part, GripperConfig):
            for j, a in zip(part.joints, part.actuators):
                spec.add_actuator(name=a, target=j, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                                  ctrlrange=[-part.max_force_n, part.max_force_n], ctrllimited=True)
    return spec


def mjcf_prefix(m: Mount) -> str:
    """Prefix of a mounted robot's MJCF names: its part prefix, or its robot name."""
    return m.prefix or f"{m.robot.name}/"


def compose(setup: SetupConfig) -> mujoco.MjModel:
    try:
        spec = mujoco.MjSpec.from_file(setup.scene) if setup.scene else mujoco.MjSpec.from_string(EMPTY_SCENE)
    except ValueError as e:
        raise VtbtError(f"MuJoCo cannot load scene {setup.scene}: {e}") from None
    spec.option.timestep = 1.0 / setup.control_hz
    # tactile cameras sit millimetres behind their gel: the near clip plane must be closer still
    spec.visual.map.znear = min(spec.visual.map.znear, 1e-4)
    if spec.option.integrator != mujoco.mjtIntegrator.mjINT_DISCRETE:  # elastic cloth needs the discrete one
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    for m in setup.mounts:
        try:
            rspec = _urdf_spec(m.robot) if m.robot.format == "urdf" else mujoco.MjSpec.from_file(m.robot.mjcf)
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
