"""MuJoCo implementations of the robot interfaces: the same part names and messages as hardware."""

from __future__ import annotations

from typing import Any

import cv2
import mujoco
import numpy as np

from ...robot.config import ArmConfig, CameraConfig, GripperConfig
from ...robot.control import ArmController, GripperController
from ...robot.kinematics import IKResult, Kinematics
from ...robot.messages import (LINEAR_SETTLE_RAD, LINEAR_SETTLE_TIMEOUT_S, ArmState, CameraFrame, GripperState,
                               ImpedanceHold, JointMove, LinearMove, MotionStatus, Stop, StreamTarget)
from ...errors import VtbtError
from .gl import renderer
from .sensors import frame_due


def _ids(model: mujoco.MjModel, kind: mujoco.mjtObj, names: list[str], what: str) -> list[int]:
    out = []
    for n in names:
        i = mujoco.mj_name2id(model, kind, n)
        if i < 0:
            raise VtbtError(f"the MuJoCo model has no {what} '{n}'")
        out.append(i)
    return out


def _emit(part: Any, command: str, **args: Any) -> None:
    """Tell a recorder (if one listens) what was commanded."""
    if part.on_command is not None:
        part.on_command(part.data.time, part.name, command, args)


class MujocoArm:
    """An arm whose control loop runs inside the lockstep simulation."""

    on_command: Any = None

    def __init__(self, name: str, cfg: ArmConfig, model: mujoco.MjModel, data: mujoco.MjData, mjcf: str, prefix: str):
        self.name, self.cfg, self.model, self.data = name, cfg, model, data
        self.home = None if cfg.home is None else cfg.home.copy()
        joints = _ids(model, mujoco.mjtObj.mjOBJ_JOINT, [prefix + j for j in cfg.joints], "joint")
        self.qadr = np.array([model.jnt_qposadr[j] for j in joints])
        self.vadr = np.array([model.jnt_dofadr[j] for j in joints])
        self.act = np.array(_ids(model, mujoco.mjtObj.mjOBJ_ACTUATOR, [prefix + a for a in cfg.actuators], "actuator"))
        root = model.body_rootid[model.jnt_bodyid[joints[0]]]
        X_WB = np.eye(4)
        X_WB[:3, 3] = data.xpos[root]
        X_WB[:3, :3] = data.xmat[root].reshape(3, 3)
        self.kinematics = Kinematics(mjcf, cfg.joints, cfg.tool, X_WB)
        self.ctrl = ArmController(cfg, self.kinematics)
        self.t = 0.0

    # -- control loop side ----------------------------------------------------------------------
    def reset(self) -> None:
        """Hold where the arm is now (after the physics state was restored)."""
        self.ctrl.reset()

    def control(self, t: float) -> None:
        d = self.data
        self.t = t
        tau = self.ctrl.step(t, d.qpos[self.qadr], d.qvel[self.vadr], d.qfrc_bias[self.vadr], d.qfrc_constraint[self.vadr])
        d.ctrl[self.act] = tau

    # -- Arm interface ------------------------------------------------------------------------
    def q(self) -> np.ndarray:
        return self.data.qpos[self.qadr].copy()

    def state(self) -> ArmState:
        d = self.data
        return ArmState(stamp_s=d.time, q=self.q(), dq=d.qvel[self.vadr].copy(), tau=self.ctrl.tau.copy(),
                        X_WT=self.kinematics.fk(self.q()), F_T=self.ctrl.F.copy(), fault=self.ctrl.fault)

    def fk(self, q: np.ndarray | None = None) -> np.ndarray:
        return self.kinematics.fk(self.q() if q is None else q)

    def jacobian(self, q: np.ndarray | None = None) -> np.ndarray:
        return self.kinematics.jacobian(self.q() if q is None else q)

    def ik(self, X_WT: np.ndarray, q0: np.ndarray | None = None) -> IKResult:
        return self.kinematics.ik(X_WT, self.q() if q0 is None else q0)

    def move_joints(self, q_goal: np.ndarray, speed_scale: float = 1.0) -> MotionStatus:
        _emit(self, "move_joints", q_goal=q_goal, speed_scale=speed_scale)
        return self.ctrl.command(JointMove(np.asarray(q_goal, float), speed_scale), self.data.time, self.q())

    def move_linear(self, X_WT: np.ndarray, speed_m_s: float | None = None, speed_rad_s: float | None = None,
                    tolerance_m: float | None = None, settle_timeout_s: float = LINEAR_SETTLE_TIMEOUT_S,
                    tolerance_rad: float = LINEAR_SETTLE_RAD) -> MotionStatus:
        cmd = LinearMove(np.asarray(X_WT, float), speed_m_s or self.cfg.linear_speed_m_s,
                         speed_rad_s or self.cfg.angular_speed_rad_s, tolerance_m, settle_timeout_s, tolerance_rad)
        _emit(self, "move_linear", X_WT=cmd.X_WT_goal, speed_m_s=cmd.speed_m_s, speed_rad_s=cmd.speed_rad_s,
              tolerance_m=tolerance_m, settle_timeout_s=settle_timeout_s, tolerance_rad=tolerance_rad)
        return self.ctrl.command(cmd, self.data.time, self.q())

    def impedance(self, X_WT: np.ndarray, stiffness: tuple[float, float] | None = None) -> MotionStatus:
        _emit(self, "impedance", X_WT=X_WT, stiffness=stiffness)
        return self.ctrl.command(ImpedanceHold(np.asarray(X_WT, float), stiffness), self.data.time, self.q())

    def stream(self, X_WT: np.ndarray) -> MotionStatus:
        _emit(self, "stream", X_WT=X_WT)
        if self.ctrl.mode == "stream" and self.ctrl.status.state == "running":
            self.ctrl.refresh(X_WT, self.data.time)
            return self.ctrl.status
        return self.ctrl.command(StreamTarget(np.asarray(X_WT, float)), self.data.time, self.q())

    def stop(self, reason: str = "stop requested") -> None:
        _emit(self, "stop", reason=reason)
        self.ctrl.command(Stop(reason), self.data.time, self.q())

    def wrench(self) -> np.ndarray:
        return self.ctrl.F.copy()


class MujocoGripper:
    on_command: Any = None

    def __init__(self, name: str, cfg: GripperConfig, model: mujoco.MjModel, data: mujoco.MjData, prefix: str):
        self.name, self.cfg, self.model, self.data = name, cfg, model, data
        self.max_width_m = cfg.max_width_m
        joints = _ids(model, mujoco.mjtObj.mjOBJ_JOINT, [prefix + j for j in cfg.joints], "joint")
        self.qadr = np.array([model.jnt_qposadr[j] for j in joints])
        self.vadr = np.array([model.jnt_dofadr[j] for j in joints])
        self.act = np.array(_ids(model, mujoco.mjtObj.mjOBJ_ACTUATOR, [prefix + a for a in cfg.actuators], "actuator"))
        self.ctrl = GripperController(cfg)
        self.dt = model.opt.timestep

    def reset(self) -> None:
        """Hold where the fingers are now (after the physics state was restored)."""
        self.ctrl.reset()

    def control(self, t: float) -> None:
        d = self.data
        d.ctrl[self.act] = self.ctrl.step(t, self.dt, d.qpos[self.qadr], d.qvel[self.vadr])

    def state(self) -> GripperState:
        c = self.ctrl
        return GripperState(self.data.time, c.width, c.width_rate, c.applied, c.held)

    def open(self, speed_m_s: float | None = None) -> MotionStatus:
        _emit(self, "open", speed_m_s=speed_m_s)
        return self.ctrl.command(self.cfg.max_width_m, speed_m_s or self.cfg.speed_m_s, self.cfg.max_force_n, False)

    def close_to(self, width_m: float, speed_m_s: float | None = None, force_n: float | None = None) -> MotionStatus:
        _emit(self, "close_to", width_m=width_m, speed_m_s=speed_m_s, force_n=force_n)
        return self.ctrl.command(width_m, speed_m_s or self.cfg.speed_m_s, force_n or self.cfg.force_n, False)

    def grasp(self, force_n: float | None = None, speed_m_s: float | None = None) -> MotionStatus:
        _emit(self, "grasp", force_n=force_n, speed_m_s=speed_m_s)
        return self.ctrl.command(0.0, speed_m_s or self.cfg.speed_m_s, force_n or self.cfg.force_n, True)

    def stop(self) -> None:
        c = self.ctrl
        if c.status.state == "running":
            c.command(c.width, c.speed, c.force, False)


class MujocoCamera:
    """Offscreen RGB-D capture (``MUJOCO_GL=egl`` headless). Pinhole intrinsics from the MJCF fovy."""

    def __init__(self, name: str, cfg: CameraConfig, model: mujoco.MjModel, data: mujoco.MjData, prefix: str = ""):
        self.name, self.cfg, self.model, self.data = name, cfg, model, data
        self.width, self.height = cfg.width, cfg.height
        self.cam_id = _ids(model, mujoco.mjtObj.mjOBJ_CAMERA, [prefix + cfg.camera], "camera")[0]
        fovy = np.radians(model.cam_fovy[self.cam_id])
        f = 0.5 * cfg.height / np.tan(fovy / 2)
        self.K = np.array([[f, 0, (cfg.width - 1) / 2], [0, f, (cfg.height - 1) / 2], [0, 0, 1.0]])
        self._renderer: Any = None
        self._frame: CameraFrame | None = None
        self.option = mujoco.MjvOption()
        self.option.geomgroup[:] = 1  # every geom group, the fingers' (4, 5) included
        m = model
        self.objects = {i: m.body(i).name for i in range(m.nbody)}
        self.objects.update({10000 + i: "flex:" + (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_FLEX, i) or str(i))
                             for i in range(m.nflex)})

    def capture(self, depth: bool = True, segmentation: bool = False,
                regions: dict[str, tuple[str, Any]] | None = None) -> CameraFrame:
        """A frame at the camera's rate: within 1 / rate_hz of the last one, that one again.

        ``regions``: label -> (flex name, vertex ids) of labelled cloth regions (a gown's collar,
        its edges); each gets a mask of the pixels where that region is visible.
        """
        f = self._frame
        if (not frame_due(f, self.data.time, self.cfg.rate_hz) and not regions
                and (f.depth_m is not None or not depth) and (f.segmentation is not None or not segmentation)):
            return f
        if regions:
            depth = segmentation = True
        if self._renderer is None:
            self._renderer = renderer(self.model, self.height, self.width)
        r, d = self._renderer, self.data
        r.update_scene(d, camera=self.cam_id, scene_option=self.option)
        rgb = r.render().copy()
        depth_m = seg = None
        if depth:
            r.enable_depth_rendering()
            r.update_scene(d, camera=self.cam_id, scene_option=self.option)
            depth_m = r.render().astype(np.float32)
            r.disable_depth_rendering()
        if segmentation:
            r.enable_segmentation_rendering()
            r.update_scene(d, camera=self.cam_id, scene_option=self.option)
            ids = r.render()
            r.disable_segmentation_rendering()
            seg = self._object_ids(ids[..., 0], ids[..., 1])
        X_WC = np.eye(4)
        X_WC[:3, 3] = d.cam_xpos[self.cam_id]
        # MuJoCo cameras look along -z with y up; the optical frame looks along +z with y down
        X_WC[:3, :3] = d.cam_xmat[self.cam_id].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
        masks = {label: self._region_mask(flex, ids, depth_m, seg, X_WC) for label, (flex, ids) in (regions or {}).items()}
        self._frame = CameraFrame(d.time, rgb, depth_m, self.K.copy(), X_WC, seg,
                                  self.objects if seg is not None else {}, masks)
        return self._frame

    def _region_mask(self, flex: str, vertex_ids: Any, depth_m: np.ndarray, seg: np.ndarray,
                     X_WC: np.ndarray, tol_m: float = 0.015) -> np.ndarray:
        """Pixels showing the triangles of ``flex`` whose vertices all carry the label, not hidden.

        Triangles are projected with the camera model and z-buffered at their mean depth; a pixel
        counts where the render shows that flex and its depth agrees with the region's.
        """
        m, d = self.model, self.data
        fid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_FLEX, flex)
        if fid < 0:
            raise VtbtError(f"no flex '{flex}' for a labelled region")
        v0, nv = m.flex_vertadr[fid], m.flex_vertnum[fid]
        e0, ne = m.flex_elemadr[fid], m.flex_elemnum[fid]
        tri = m.flex_elem[m.flex_elemdataadr[fid]: m.flex_elemdataadr[fid] + 3 * ne].reshape(ne, 3)
        label = np.zeros(nv, bool)
        label[np.asarray(vertex_ids, int)] = True
        tri = tri[label[tri].all(axis=1)]
        zbuf = np.full(depth_m.shape, np.inf, np.float32)
        if len(tri):
            P = d.flexvert_xpos[v0: v0 + nv]
            R, t = X_WC[:3, :3], X_WC[:3, 3]
            pc = (P - t) @ R  # optical frame
            uv = (pc @ self.K.T)[:, :2] / np.maximum(pc[:, 2:3], 1e-6)
            for a, b, c in tri:
                z = float(pc[[a, b, c], 2].mean())
                if z <= 0:
                    continue
                pts = uv[[a, b, c]]
                lo = np.maximum(np.floor(pts.min(0)).astype(int), 0)
                hi = np.minimum(np.ceil(pts.max(0)).astype(int) + 1, [self.width, self.height])
                if np.any(hi <= lo):
                    continue  # off screen
                layer = np.zeros((hi[1] - lo[1], hi[0] - lo[0]), np.uint8)
                poly = np.round((pts - lo) * 16).astype(np.int32)  # 4 fractional bits
                cv2.fillConvexPoly(layer, poly, 1, lineType=cv2.LINE_8, shift=4)
                win = zbuf[lo[1]:hi[1], lo[0]:hi[0]]
                np.minimum(win, np.where(layer.astype(bool), z, np.inf), out=win)
        return (seg == 10000 + fid) & (np.abs(zbuf - depth_m) < tol_m)

    def _object_ids(self, objid: np.ndarray, objtype: np.ndarray) -> np.ndarray:
        """Per pixel: the body of a geom, 10000 + flex id for cloth, -1 for nothing."""
        out = np.full(objid.shape, -1, np.int32)
        geom = objtype == int(mujoco.mjtObj.mjOBJ_GEOM)
        out[geom] = self.model.geom_bodyid[objid[geom]]
        flex = objtype == int(mujoco.mjtObj.mjOBJ_FLEX)
        out[flex] = 10000 + objid[flex]
        return out

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
