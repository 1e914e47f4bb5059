"""Robot and setup configs: the schema of ``robots/<robot>/robot.yaml`` and ``robots/<setup>/setup.yaml``.

A *robot* is a robot-only MJCF (what Pinocchio and MuJoCo both load) plus its parts: which joints
make the arm, its limits and gains, the gripper, the sensors. A *setup* is one physical station:
a task scene and the robots mounted in it (several arms get part-name prefixes, ``left_arm``).
Bad files are reported like bad trees: every problem, with file:line:column.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import yamlsrc
from ..yamlsrc import LList, LMap, Mark
from ..errors import Diagnostic, TreeLoadError, VtbtError

ROBOTS_DIR = Path(__file__).resolve().parents[2] / "robots"


class ConfigError(TreeLoadError):
    """A robot or setup file has problems; every one is listed with its position."""


@dataclass
class ArmConfig:
    joints: list[str]
    tool: str
    actuators: list[str]
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    effort: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    translational_stiffness: float = 600.0  # N/m
    rotational_stiffness: float = 30.0  # N m/rad
    damping_ratio: float = 1.0
    nullspace_kp: float = 5.0
    settle_force_n: float = 20.0  # bound of the integral a linear move settles with (a load's pull it overcomes)
    settle_torque_n_m: float = 2.0  # ... and of its torque
    wrench_limit_n: float = 60.0  # the guard in the control loop stops the arm above this
    velocity_guard: float = 1.25  # stop if any |dq| exceeds this multiple of its limit
    watchdog_s: float = 0.2  # streamed targets older than this stop the arm
    home: np.ndarray | None = None
    linear_speed_m_s: float = 0.15
    angular_speed_rad_s: float = 0.8


@dataclass
class GripperConfig:
    joints: list[str]
    actuators: list[str]
    max_width_m: float
    force_n: float = 40.0  # default grip force per finger
    max_force_n: float = 120.0
    speed_m_s: float = 0.1
    max_speed_m_s: float = 0.15
    kp: float = 3000.0  # N/m per finger
    kd: float = 30.0
    min_object_m: float = 0.0003  # narrower than this when stalled = closed on nothing (cloth is ~0.5 mm)


@dataclass
class CameraConfig:
    camera: str
    width: int = 640
    height: int = 480
    rate_hz: float = 30.0


@dataclass
class SensorConfig:
    """A part the senses layer simulates (tactile pads, touch arrays); kept as raw settings here."""

    type: str
    settings: dict[str, Any]


@dataclass
class RobotConfig:
    name: str
    path: str  # robot.yaml
    mjcf: str  # the robot model file: MJCF, or a URDF (``format`` says which)
    parts: dict[str, Any]  # part name -> ArmConfig | GripperConfig | CameraConfig | SensorConfig
    format: str = "mjcf"
    keep_visual: bool = False  # URDF only: keep visual geoms (a model with no collision geoms, e.g. a mannequin)


@dataclass
class Mount:
    robot: RobotConfig
    mount: str  # scene site/body the robot's root attaches to ("" = world origin)
    prefix: str  # prepended to every MJCF name and part name


@dataclass
class SetupConfig:
    name: str
    path: str
    scene: str | None
    mounts: list[Mount]
    parts: dict[str, Any] = field(default_factory=dict)  # parts of the scene itself (cameras)
    control_hz: float = 500.0
    episode: str | None = None  # a Python file whose randomize(model, data, rng) sets up each seeded episode


class _Reader:
    """Typed field access with positioned problems."""

    def __init__(self, path: str):
        self.path = path
        self.diags: list[Diagnostic] = []

    def err(self, mark: Mark, msg: str) -> None:
        self.diags.append(Diagnostic(mark.file, mark.line, mark.column, msg))

    def load(self) -> LMap | None:
        try:
            text = Path(self.path).read_text(encoding="utf-8")
        except OSError as e:
            raise VtbtError(f"cannot read {self.path}: {e}") from None
        try:
            doc, dups = yamlsrc.load(text, self.path)
        except yamlsrc.YamlSyntaxError as e:
            self.err(e.mark, e.message)
            return None
        for m, msg in dups:
            self.err(m, msg)
        if not isinstance(doc, LMap):
            self.err(Mark(self.path, 1, 1), "expected a mapping")
            return None
        return doc

    def known(self, m: LMap, fields: set[str], what: str) -> None:
        import difflib

        for k in m:
            if k not in fields:
                close = difflib.get_close_matches(k, fields, n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                self.err(m.kmark(k), f"unknown field '{k}' in {what}{hint}")

    def get(self, m: LMap, key: str, kind: type | tuple[type, ...], default: Any = ..., what: str = "") -> Any:
        if key not in m:
            if default is ...:
                self.err(m.mark, f"{what or 'this mapping'} needs '{key}:'")
                return None
            return default
        v = m[key]
        ok = isinstance(v, kind) and not (isinstance(v, bool) and bool not in (kind if isinstance(kind, tuple) else (kind,)))
        if not ok:
            names = "/".join(k.__name__ for k in (kind if isinstance(kind, tuple) else (kind,)))
            self.err(m.vmark(key), f"'{key}' must be {names}, got {v!r}")
            return None if default is ... else default
        return v

    def vector(self, m: LMap, key: str, n: int, default: Any = ..., positive: bool = True) -> np.ndarray | None:
        v = self.get(m, key, (LList, list, int, float), default)
        if v is None:
            return None
        if isinstance(v, (int, float)):
            v = [v] * n
        if len(v) != n or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            self.err(m.vmark(key), f"'{key}' must be {n} numbers (or one for all), got {v!r}")
            return None
        arr = np.asarray(v, float)
        if positive and np.any(arr <= 0):
            self.err(m.vmark(key), f"'{key}' must be > 0")
            return None
        return arr

    def names(self, m: LMap, key: str, default: Any = ...) -> list[str] | None:
        v = self.get(m, key, (LList, list), default)
        if v is None:
            return None
        if not all(isinstance(x, str) for x in v):
            self.err(m.vmark(key), f"'{key}' must be a list of names")
            return None
        return list(v)


_ARM = {"type", "joints", "tool", "actuators", "limits", "gains", "impedance", "wrench_limit_n", "watchdog_s", "home",
        "velocity_guard", "linear_speed_m_s", "angular_speed_rad_s"}
_GRIPPER = {"type", "joints", "actuators", "max_width_m", "force_n", "max_force_n", "speed_m_s", "max_speed_m_s", "kp", "kd",
            "min_object_m"}
_CAMERA = {"type", "camera", "width", "height", "rate_hz"}


def _parse_part(r: _Reader, name: str, p: Any, mark: Mark) -> Any:
    if not isinstance(p, LMap):
        r.err(mark, f"part '{name}' must be a mapping with 'type:'")
        return None
    kind = r.get(p, "type", str, what=f"part '{name}'")
    if kind == "arm":
        r.known(p, _ARM, f"arm part '{name}'")
        joints = r.names(p, "joints")
        if not joints:
            return None
        n = len(joints)
        lim = r.get(p, "limits", LMap, what=f"arm '{name}'")
        gains = r.get(p, "gains", LMap, what=f"arm '{name}'")
        if lim is None or gains is None:
            return None
        r.known(lim, {"velocity", "acceleration", "jerk", "effort"}, "limits")
        r.known(gains, {"kp", "kd"}, "gains")
        imp = r.get(p, "impedance", LMap, yamlsrc.new_map(r.path))
        r.known(imp, {"translational", "rotational", "damping_ratio", "nullspace_kp", "settle_force_n",
                      "settle_torque_n_m"}, "impedance")
        vals = dict(velocity=r.vector(lim, "velocity", n), acceleration=r.vector(lim, "acceleration", n),
                    jerk=r.vector(lim, "jerk", n), effort=r.vector(lim, "effort", n),
                    kp=r.vector(gains, "kp", n), kd=r.vector(gains, "kd", n))
        home = r.vector(p, "home", n, None, positive=False)
        if any(v is None for v in vals.values()):
            return None
        return ArmConfig(
            joints=joints, tool=r.get(p, "tool", str, what=f"arm '{name}'") or "", actuators=r.names(p, "actuators", joints),
            translational_stiffness=float(r.get(imp, "translational", (int, float), 600.0)),
            rotational_stiffness=float(r.get(imp, "rotational", (int, float), 30.0)),
            damping_ratio=float(r.get(imp, "damping_ratio", (int, float), 1.0)),
            nullspace_kp=float(r.get(imp, "nullspace_kp", (int, float), 5.0)),
            settle_force_n=float(r.get(imp, "settle_force_n", (int, float), 20.0)),
            settle_torque_n_m=float(r.get(imp, "settle_torque_n_m", (int, float), 2.0)),
            wrench_limit_n=float(r.get(p, "wrench_limit_n", (int, float), 60.0)),
            watchdog_s=float(r.get(p, "watchdog_s", (int, float), 0.2)),
            velocity_guard=float(r.get(p, "velocity_guard", (int, float), 1.25)),
            linear_speed_m_s=float(r.get(p, "linear_speed_m_s", (int, float), 0.15)),
            angular_speed_rad_s=float(r.get(p, "angular_speed_rad_s", (int, float), 0.8)),
            home=home, **vals)
    if kind == "gripper":
        r.known(p, _GRIPPER, f"gripper part '{name}'")
        joints = r.names(p, "joints")
        width = r.get(p, "max_width_m", (int, float), what=f"gripper '{name}'")
        if not joints or width is None:
            return None
        num = {k: float(r.get(p, k, (int, float), getattr(GripperConfig, k))) for k in
               ("force_n", "max_force_n", "speed_m_s", "max_speed_m_s", "kp", "kd", "min_object_m")}
        return GripperConfig(joints=joints, actuators=r.names(p, "actuators", joints), max_width_m=float(width), **num)
    if kind == "camera":
        r.known(p, _CAMERA, f"camera part '{name}'")
        return CameraConfig(camera=r.get(p, "camera", str, name), width=int(r.get(p, "width", int, 640)),
                            height=int(r.get(p, "height", int, 480)), rate_hz=float(r.get(p, "rate_hz", (int, float), 30.0)))
    if kind in ("tactile", "touch", "wrench", "latch", "cloth_lock", "episode", "truth"):
        return SensorConfig(kind, {k: v for k, v in p.items() if k != "type"})
    if kind is not None:
        r.err(p.vmark("type"), f"part type '{kind}' unknown (arm, gripper, camera, tactile, touch, wrench, latch, "
              "cloth_lock, episode, truth)")
    return None


def package_dirs() -> list[Path]:
    """Where ``package://NAME/...`` is looked up: $VTBT_PACKAGE_PATH, then installed share/ trees
    (PyPI robot-description packages such as example-robot-data install under cmeel.prefix/share)."""
    import site
    import sys

    dirs = [Path(p) for p in os.environ.get("VTBT_PACKAGE_PATH", "").split(os.pathsep) if p]
    for sp in [*site.getsitepackages(), site.getusersitepackages(), *sys.path]:
        dirs.append(Path(sp) / "cmeel.prefix" / "share")
    dirs.append(Path(sys.prefix) / "share")
    return [d for d in dict.fromkeys(dirs) if d.is_dir()]


def resolve_package_uri(uri: str) -> str | None:
    rest = uri[len("package://"):]
    for d in package_dirs():
        cand = d / rest
        if cand.exists():
            return str(cand)
    return None


def resolve(name_or_path: str, filename: str) -> str:
    """A robot/setup by folder name under robots/, or a path to its folder or YAML file."""
    p = Path(name_or_path)
    for cand in (p, p / filename, ROBOTS_DIR / name_or_path / filename, ROBOTS_DIR / name_or_path):
        if cand.is_file():
            return str(cand)
    known = sorted(d.name for d in ROBOTS_DIR.iterdir() if (d / filename).is_file()) if ROBOTS_DIR.is_dir() else []
    raise VtbtError(f"no {filename} for '{name_or_path}' (robots/ has: {', '.join(known) or 'none'})")


def load_robot(name_or_path: str) -> RobotConfig:
    path = resolve(name_or_path, "robot.yaml")
    r = _Reader(path)
    doc = r.load()
    cfg = None
    if doc is not None:
        r.known(doc, {"name", "mjcf", "urdf", "parts", "description", "keep_visual"}, "robot.yaml")
        name = r.get(doc, "name", str, what="robot.yaml")
        fmt = "urdf" if "urdf" in doc else "mjcf"
        if "urdf" in doc and "mjcf" in doc:
            r.err(doc.kmark("urdf"), "give one robot model: 'mjcf:' or 'urdf:'")
        mjcf = r.get(doc, fmt, str, what="robot.yaml (a robot model: 'mjcf:' or 'urdf:')")
        parts_map = r.get(doc, "parts", LMap, what="robot.yaml")
        parts: dict[str, Any] = {}
        if mjcf is not None:
            if mjcf.startswith("package://"):
                found = resolve_package_uri(mjcf)
                mjcf_path = found or mjcf
            else:
                mjcf_path = os.path.normpath(os.path.join(os.path.dirname(path), mjcf))
            if not os.path.isfile(mjcf_path):
                r.err(doc.vmark(fmt), f"{fmt.upper()} file not found: {mjcf_path}")
        if parts_map is not None:
            for pname, p in parts_map.items():
                part = _parse_part(r, pname, p, parts_map.vmark(pname))
                if part is not None:
                    parts[pname] = part
        if name and mjcf:
            cfg = RobotConfig(name=name, path=path, mjcf=mjcf_path, parts=parts, format=fmt,
                              keep_visual=bool(r.get(doc, "keep_visual", bool, False)))
    if r.diags or cfg is None:
        raise ConfigError(r.diags or [Diagnostic(path, 1, 1, "invalid robot config")])
    return cfg


def load_setup(name_or_path: str) -> SetupConfig:
    """A setup.yaml, or a bare robot (robot.yaml) on an empty floor."""
    try:
        path = resolve(name_or_path, "setup.yaml")
    except VtbtError:
        robot = load_robot(name_or_path)  # a robot alone: mounted at the world origin
        return SetupConfig(name=robot.name, path=robot.path, scene=None, mounts=[Mount(robot, "", "")])
    r = _Reader(path)
    doc = r.load()
    out = None
    if doc is not None:
        r.known(doc, {"name", "scene", "robots", "parts", "control_hz", "description", "episode"}, "setup.yaml")
        name = r.get(doc, "name", str, what="setup.yaml")
        scene = r.get(doc, "scene", str, None)
        scene_path = None
        if scene is not None:
            scene_path = os.path.normpath(os.path.join(os.path.dirname(path), scene))
            if not os.path.isfile(scene_path):
                r.err(doc.vmark("scene"), f"scene file not found: {scene_path}")
        episode = r.get(doc, "episode", str, None)
        episode_path = None
        if episode is not None:
            episode_path = os.path.normpath(os.path.join(os.path.dirname(path), episode))
            if not os.path.isfile(episode_path):
                r.err(doc.vmark("episode"), f"episode file not found: {episode_path}")
        mounts = []
        robots = r.get(doc, "robots", LList, what="setup.yaml") or []
        for i, item in enumerate(robots):
            if not isinstance(item, LMap):
                r.err(robots.imark(i), "each robot is {robot: NAME, mount: SITE, prefix: PREFIX}")
                continue
            r.known(item, {"robot", "mount", "prefix"}, "robots entry")
            rname = r.get(item, "robot", str, what="robots entry")
            if rname is None:
                continue
            rpath = os.path.normpath(os.path.join(os.path.dirname(path), rname))
            try:
                robot = load_robot(rpath if os.path.exists(rpath) else rname)
            except ConfigError as e:
                r.diags.extend(e.diagnostics)
                continue
            except VtbtError as e:
                r.err(item.vmark("robot"), str(e))
                continue
            mounts.append(Mount(robot, r.get(item, "mount", str, ""), r.get(item, "prefix", str, "")))
        parts = {}
        pm = r.get(doc, "parts", LMap, yamlsrc.new_map(path))
        for pname, p in pm.items():
            part = _parse_part(r, pname, p, pm.vmark(pname))
            if part is not None:
                parts[pname] = part
        hz = float(r.get(doc, "control_hz", (int, float), 500.0))
        if name:
            out = SetupConfig(name=name, path=path, scene=scene_path, mounts=mounts, parts=parts, control_hz=hz,
                              episode=episode_path)
    if r.diags or out is None:
        raise ConfigError(r.diags or [Diagnostic(path, 1, 1, "invalid setup config")])
    return out
