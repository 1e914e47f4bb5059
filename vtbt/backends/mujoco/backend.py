"""Lockstep MuJoCo simulation that owns the robot's clock and runs its control loop.

The clock is ``MjData.time``. A tick of period ``dt`` runs ``round(dt / timestep)`` physics steps;
before each step every controller (arm, gripper) computes its command from that step's state
(``mj_step1`` -> control -> ``mj_step2``), so control runs at the physics rate (500 Hz by default)
and the guards see every step. Parts that judge contact forces (the cloth lock) look after
``mj_step2`` (``after_step``): between the two halves the constraint forces are not yet solved
(``efc_force`` is scratch memory there: it read NaN and 10^5 N on a pinched shirt). Runs are reproducible under a seed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from ...errors import VtbtError
from ...robot.config import ArmConfig, CameraConfig, GripperConfig, SensorConfig, SetupConfig, load_setup
from ...robot.robot import Robot
from ..base import Backend, register_backend
from .parts import MujocoArm, MujocoCamera, MujocoGripper
from .sensors import MujocoTactile, MujocoTouch
from .scene_parts import MujocoClothLock, MujocoEpisode, MujocoLatch, MujocoTruth, load_episode_module
from .scene import compose, mjcf_prefix

# Used when no robot and no scene is given: a floor and a block, so a run exercises real stepping.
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
    """Args:
        robot: a setup or robot name under robots/ (or a path); its parts become ``self.robot``.
        scene: an MJCF file to simulate without robot parts.
    """

    def __init__(self, robot: str | SetupConfig | None = None, scene: str | None = None, **_: Any) -> None:
        super().__init__()
        self.setup = load_setup(robot) if isinstance(robot, str) else robot
        if self.setup is not None:
            self.model = compose(self.setup)
        else:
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
        self.controllers: list[Any] = []
        self.observers: list[Any] = []
        self.episode_module = None
        self.episode_info: dict[str, Any] = {}
        if self.setup is not None and self.setup.episode:
            self.episode_module = load_episode_module(self.setup.episode)
        self._build_parts()

    def _build_parts(self) -> None:
        self.controllers, self.observers = [], []
        if self.setup is None:
            self.robot = None
            return
        mujoco.mj_resetData(self.model, self.data)
        self._apply_home()
        mujoco.mj_forward(self.model, self.data)
        parts: dict[str, Any] = {}
        for m in self.setup.mounts:
            pre = mjcf_prefix(m)
            for pname, cfg in m.robot.parts.items():
                full = m.prefix + pname
                if isinstance(cfg, ArmConfig):
                    parts[full] = MujocoArm(full, cfg, self.model, self.data, m.robot.mjcf, pre)
                elif isinstance(cfg, GripperConfig):
                    parts[full] = MujocoGripper(full, cfg, self.model, self.data, pre)
                elif isinstance(cfg, CameraConfig):
                    parts[full] = MujocoCamera(full, cfg, self.model, self.data, pre)
                elif isinstance(cfg, SensorConfig) and cfg.type == "tactile":
                    parts[full] = MujocoTactile(full, cfg.settings, self.model, self.data, pre)
                elif isinstance(cfg, SensorConfig) and cfg.type == "touch":
                    parts[full] = MujocoTouch(full, cfg.settings, self.model, self.data, pre)
        for pname, cfg in self.setup.parts.items():
            if isinstance(cfg, CameraConfig):
                parts[pname] = MujocoCamera(pname, cfg, self.model, self.data)
            elif isinstance(cfg, SensorConfig) and cfg.type == "touch":
                parts[pname] = MujocoTouch(pname, cfg.settings, self.model, self.data, "")
            elif isinstance(cfg, SensorConfig) and cfg.type == "latch":
                parts[pname] = MujocoLatch(pname, cfg.settings, self.model, self.data)
            elif isinstance(cfg, SensorConfig) and cfg.type == "cloth_lock":
                parts[pname] = MujocoClothLock(pname, cfg.settings, self.model, self.data)
            elif isinstance(cfg, SensorConfig) and cfg.type == "episode":
                parts[pname] = MujocoEpisode(pname, self._new_episode)
            elif isinstance(cfg, SensorConfig) and cfg.type == "truth":
                labels_fn = getattr(self.episode_module, "labels", None)
                labels = labels_fn(self.model) if callable(labels_fn) else {}
                parts[pname] = MujocoTruth(pname, cfg.settings, self.model, self.data, labels, lambda: self.episode_info)
        self.controllers = [p for p in parts.values() if hasattr(p, "control")]
        self.observers = [p for p in parts.values() if hasattr(p, "after_step")]
        self.robot = Robot(self.setup.name, parts)

    def _apply_home(self) -> None:
        """Arms start at their configured home posture."""
        for m in self.setup.mounts:
            for cfg in m.robot.parts.values():
                if isinstance(cfg, ArmConfig) and cfg.home is not None:
                    for j, q in zip(cfg.joints, cfg.home):
                        jid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, mjcf_prefix(m) + j)
                        self.data.qpos[self.model.jnt_qposadr[jid]] = q

    def _randomize(self, seed: int | None) -> None:
        """The setup's episode randomiser (``episode:`` in setup.yaml), then latches re-armed."""
        if self.episode_module is None:
            return
        info = self.episode_module.randomize(self.model, self.data, np.random.default_rng(seed))
        self.episode_info = dict(info or {}, seed=seed)
        mujoco.mj_forward(self.model, self.data)
        for p in self.robot.parts.values():
            if isinstance(p, MujocoLatch):
                p.arm()

    def _new_episode(self, seed: int) -> dict[str, Any]:
        """A new seeded episode in place (the ``episode`` part): arms home, scene re-randomised.

        The parts stay the same objects (skills hold them) and the clock keeps running, so sensor
        rates still hold; every controller forgets its motion."""
        t = self.data.time
        mujoco.mj_resetData(self.model, self.data)
        self.data.time = t
        self._apply_home()
        mujoco.mj_forward(self.model, self.data)
        for c in self._stateful():
            if hasattr(c, "ctrl"):
                c.ctrl.reset()
            elif hasattr(c, "reset"):
                c.reset()
        self._randomize(seed)
        return self.episode_info

    def start(self, seed: int | None) -> None:
        self.rng = np.random.default_rng(seed)
        if self.setup is not None:
            self._build_parts()  # fresh controllers, arms at home
            self._randomize(seed)
        else:
            mujoco.mj_resetData(self.model, self.data)
            mujoco.mj_forward(self.model, self.data)

    def _stateful(self) -> list[Any]:
        return self.controllers + [o for o in self.observers if o not in self.controllers]

    def step(self) -> None:
        """One physics step with the control loop in it."""
        m, d = self.model, self.data
        if self.controllers:
            mujoco.mj_step1(m, d)
            t = d.time
            for c in self.controllers:
                c.control(t)
            mujoco.mj_step2(m, d)
        else:
            mujoco.mj_step(m, d)
        for o in self.observers:
            o.after_step(d.time)

    def run_until(self, status: Any, max_steps: int = 6000) -> Any:
        """Step until a MotionStatus is done (or ``max_steps``); for scripts, tests and benchmarks."""
        for _ in range(max_steps):
            self.step()
            if status.done:
                break
        return status

    def advance(self, dt_s: float) -> None:
        for _ in range(max(1, round(dt_s / self.model.opt.timestep))):
            self.step()

    def stop_motion(self) -> None:
        if self.robot is not None:
            self.robot.stop()
        else:
            self.data.ctrl[:] = 0.0

    def get_state(self) -> np.ndarray:
        """The full physics state (reset to it with ``set_state``)."""
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        out = np.empty(mujoco.mj_stateSize(self.model, spec))
        mujoco.mj_getState(self.model, self.data, out, spec)
        return out

    def set_state(self, state: np.ndarray) -> None:
        mujoco.mj_setState(self.model, self.data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        mujoco.mj_forward(self.model, self.data)
        for c in self._stateful():  # hold where the restored state is, not where we were
            if hasattr(c, "reset"):
                c.reset()

    def close(self) -> None:
        if self.robot is not None:
            for p in self.robot.parts.values():
                if hasattr(p, "close"):
                    p.close()

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "lockstep": True, "robot": self.setup.name if self.setup else None,
                "scene": self.scene or (self.setup.scene if self.setup else "default"),
                "timestep_s": self.model.opt.timestep}
