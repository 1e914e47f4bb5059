"""Simulated senses in MuJoCo: GelSight-like tactile pads and binary touch arrays.

Both are read at their own rate: a read within ``1 / rate_hz`` of the last frame returns that
frame again (with its stamp), so a 50 Hz tree and a 500 Hz control loop never render more than
the sensor would deliver.
"""

from __future__ import annotations

from typing import Any

import cv2
import mujoco
import numpy as np

from ...errors import VtbtError
from ...robot.messages import TactileFrame, TouchArray
from .forces import connect_force, contact_force_on
from .gelsight import GelConfig, GelSightModel
from .gl import renderer


def frame_due(frame: Any, now_s: float, rate_hz: float) -> bool:
    """Whether a sensor running at ``rate_hz`` has a new frame at ``now_s`` after ``frame``."""
    return frame is None or now_s - frame.stamp_s >= 1.0 / rate_hz - 1e-9


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str, what: str) -> int:
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise VtbtError(f"the MuJoCo model has no {what} '{name}'")
    return i


FACE_TOL_M = 0.002  # a contact this close to the gel's plane is on the gel (flex radius + penetration)


class MujocoTactile:
    """An optical tactile pad: depth seen from behind the gel -> indentation -> shaded image + markers.

    Settings (robot.yaml, ``type: tactile``): ``camera`` (the orthographic camera behind the gel),
    ``pad_geom``, ``hide_group`` (the geom group of this finger, hidden from its own view),
    ``rate_hz``, and ``gel:`` with the :class:`GelConfig` gains.
    """

    def __init__(self, name: str, settings: dict[str, Any], model: mujoco.MjModel, data: mujoco.MjData, prefix: str):
        self.name, self.model, self.data = name, model, data
        try:
            self.cfg = GelConfig.from_settings(dict(settings.get("gel", {})))
        except (TypeError, ValueError) as e:
            raise VtbtError(f"tactile part '{name}': {e}") from None
        self.rate_hz = float(settings.get("rate_hz", 30.0))
        self.cam = _id(model, mujoco.mjtObj.mjOBJ_CAMERA, prefix + settings["camera"], "camera")
        self.pad = _id(model, mujoco.mjtObj.mjOBJ_GEOM, prefix + settings["pad_geom"], "geom")
        if model.cam_projection[self.cam] != mujoco.mjtProjection.mjPROJ_ORTHOGRAPHIC:
            raise VtbtError(f"tactile part '{name}': camera '{settings['camera']}' must be orthographic")
        self.cfg.m_per_px = float(model.cam_fovy[self.cam]) / self.cfg.height
        self.gel = GelSightModel(self.cfg)
        self.option = mujoco.MjvOption()
        self.option.geomgroup[:] = 1
        self.option.geomgroup[int(settings.get("hide_group", 4))] = 0
        self.option.sitegroup[:] = 0  # sites, cameras, lights are markers, not matter
        self.option.flexgroup[:] = 1
        self.option.flags[mujoco.mjtVisFlag.mjVIS_STATIC] = 1
        self._renderer: Any = None
        self._frame: TactileFrame | None = None
        self.last_indentation: np.ndarray | None = None

    def forces(self) -> tuple[float, np.ndarray, bool]:
        """(normal force pressing the gel, shear in image (u, v) axes, whether cloth touches), N.

        The normal force is the sum of the contacts' own normal forces over the contacts on the gel
        face (not on the pad's sides): a cloth pinched between two pads is a crumple of triangles
        whose contact normals scatter (flex-box collision), so the projection of their net force
        onto the face normal can cancel while the gel is pressed hard."""
        m, d = self.model, self.data
        R = d.cam_xmat[self.cam].reshape(3, 3)  # columns: camera x, y, z in world
        face = d.cam_xpos[self.cam] - self.cfg.camera_gap_m * R[:, 2]  # the camera looks along -z
        total = np.zeros(3)
        pressed = 0.0
        cloth = False
        for i in range(d.ncon):
            c = d.contact[i]
            if c.geom[0] != self.pad and c.geom[1] != self.pad:
                continue
            fn, fw = contact_force_on(m, d, i, self.pad)
            total += fw
            if abs(float((c.pos - face) @ R[:, 2])) <= FACE_TOL_M:
                pressed += fn
            cloth = cloth or bool(c.flex[0] >= 0 or c.flex[1] >= 0)
        held = self._held_force()
        total += held
        normal = pressed + max(float(held @ R[:, 2]), 0.0)  # a held cloth pulling into the gel presses it too
        shear = np.array([total @ R[:, 0], -(total @ R[:, 1])])  # image u = camera x, v = -camera y
        return normal, shear, cloth

    def _held_force(self) -> np.ndarray:
        """Force (world) that active connect equalities hanging on this pad's finger put on it: a
        simulated cloth grasp lock stands in for the pinch (its friction and the part of the
        squeeze it takes up), so the gel feels it."""
        m, d = self.model, self.data
        if not m.neq:
            return np.zeros(3)
        body = m.geom_bodyid[self.pad]
        return connect_force(d, np.flatnonzero((m.eq_obj1id == body) & (m.eq_type == mujoco.mjtEq.mjEQ_CONNECT)))

    def surface(self) -> np.ndarray:
        """Distance (m) of whatever faces the gel, from the gel surface, per pixel."""
        cfg = self.cfg
        if self._renderer is None:
            h, w = max(8, int(round(cfg.height * cfg.depth_scale))), max(8, int(round(cfg.width * cfg.depth_scale)))
            self._renderer = renderer(self.model, h, w)
            self._renderer.enable_depth_rendering()
        r = self._renderer
        r.update_scene(self.data, camera=self.cam, scene_option=self.option)
        depth = r.render()
        if depth.shape != (cfg.height, cfg.width):
            depth = cv2.resize(depth, (cfg.width, cfg.height), interpolation=cv2.INTER_LINEAR)
        depth -= cfg.camera_gap_m
        return depth

    def read(self) -> TactileFrame:
        now = self.data.time
        if not frame_due(self._frame, now, self.rate_hz):
            return self._frame
        normal, shear, cloth = self.forces()
        ind = self.gel.indentation(self.surface(), normal, cloth)
        img, markers, disp = self.gel.render(ind, shear)
        self.last_indentation = ind
        self._frame = TactileFrame(now, img, markers, disp, normal, shear, normal > self.cfg.contact_force_n)
        return self._frame

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class MujocoTouch:
    """N binary touch sensors: MuJoCo ``touch`` sensors on sites, thresholded (0.01 N default).

    Settings (``type: touch``): ``sensors`` (touch sensor names), ``threshold_n``, ``rate_hz``.
    """

    def __init__(self, name: str, settings: dict[str, Any], model: mujoco.MjModel, data: mujoco.MjData, prefix: str):
        self.name, self.model, self.data = name, model, data
        names = list(settings.get("sensors", []))
        if not names:
            raise VtbtError(f"touch part '{name}' lists no sensors")
        ids = [_id(model, mujoco.mjtObj.mjOBJ_SENSOR, prefix + n, "sensor") for n in names]
        for n, i in zip(names, ids):
            if model.sensor_type[i] != mujoco.mjtSensor.mjSENS_TOUCH:
                raise VtbtError(f"touch part '{name}': sensor '{n}' is not a touch sensor")
        self.adr = np.array([model.sensor_adr[i] for i in ids])
        self.names = tuple(names)
        self.threshold = float(settings.get("threshold_n", 0.01))
        self.rate_hz = float(settings.get("rate_hz", 100.0))
        self._frame: TouchArray | None = None

    def read(self) -> TouchArray:
        now = self.data.time
        if not frame_due(self._frame, now, self.rate_hz):
            return self._frame
        force = self.data.sensordata[self.adr].copy()
        self._frame = TouchArray(now, force > self.threshold, force, self.names)
        return self._frame
