"""Skill ``mask_rcnn_grasp``: grasp a hanging gown at the collar, then at the edge next to it.

1. *Segment*: one RGB-D frame of ``camera``; the Mask R-CNN gives collar and edge masks.
2. *Plan* (``geometry.py``): first grasp point on the collar near the hanging point; second grasp
   point on the segmented edge next to the first one; both back-projected with depth to world. The
   edge's side of the collar decides the hands: the arm on the edge's side takes the edge (it comes
   from outside, along the collar, fingers straddling the cloth), the other arm takes the collar
   from above.
3. *Grasp*, one hand after the other: open, joint motion (IK) to a pre-grasp ``pre_grasp_m`` back
   along the approach, straight-line approach to the point, close with ``force_n``, then *confirm
   by touch*: both pads of that gripper must press with ``min_pinch_n`` within ``confirm_s``
   (tactile frames) and, where the robot has a ``PREFIX_cloth_lock`` part (the simulator's pinch
   lock, vtbt/backends/mujoco/scene_parts.py), it must report the cloth held - pads squeezed
   against each other beside the cloth feel force too. Not confirmed: reopen, back off, go 1.5 cm
   deeper, ``retries`` times.

SUCCESS when both hands hold (or, with ``execute: false``, once the grasps are planned - the mode a
recording replays in); FAILURE with the reason: no collar/edge segmented, no IK, a motion guard,
no tactile contact. Outputs are the grasp poses (X_WT, world) and which arm made each.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from py_trees.common import Status

from skills.common.motion import robot_of
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.bt.skill import Skill
from vtbt.errors import VtbtError
from vtbt.perception.pinhole import backproject
from vtbt.robot.interfaces import Arm, Camera, ClothLock, Gripper, TactileSensor

from .geometry import collar_grasp_point, edge_grasp_point, local_normal

_MODELS: dict[str, Any] = {}  # weights path -> loaded model (load once per process)


def _model(path: str) -> Any:
    if path not in _MODELS:
        import torch

        from .model import load_model

        torch.set_num_threads(min(2, torch.get_num_threads()))
        _MODELS[path] = load_model(path)
    return _MODELS[path]


def collar_pose(p: np.ndarray, away: float = 0.0, tilt_deg: float = 0.0) -> np.ndarray:
    """Tool pointing down, tilted by ``tilt_deg`` in the cloth's plane toward ``away`` * world y
    (away from the arm's base: a shorter reach); fingers open along world x, across the cloth."""
    a = np.radians(tilt_deg)
    z = np.array([0.0, away * np.sin(a), -np.cos(a)])
    y = np.array([1.0, 0.0, 0.0])
    X = np.eye(4)
    X[:3, :3] = np.stack([np.cross(y, z), y, z], axis=1)
    X[:3, 3] = p
    return X


def edge_pose(p: np.ndarray, approach: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Tool z along the horizontal ``approach`` (into the edge, from outside the gown), fingers
    opening along the cloth's horizontal ``normal`` (so they straddle it)."""
    z = approach / np.linalg.norm(approach)
    y = normal - (normal @ z) * z
    y /= np.linalg.norm(y)
    X = np.eye(4)
    X[:3, :3] = np.stack([np.cross(y, z), y, z], axis=1)
    X[:3, 3] = p
    return X


@register_skill("mask_rcnn_grasp")
class MaskRcnnGrasp(Skill):
    """Segment the gown (Mask R-CNN), grasp the collar near the hanging point with one hand and the
    edge next to it with the other, confirm both by tactile contact. See the module docstring."""

    params = {
        "camera": Param("str", "front", "RGB-D camera part"),
        "weights": Param("str", "", "Mask R-CNN checkpoint ('' = the shipped skills/mask_rcnn_grasp/weights)"),
        "score_thresh": Param("float", 0.5, "detections below this score are ignored", range=(0.0, 1.0)),
        "edge_score_thresh": Param("float", 0.3, "edge detections below this are ignored (they are searched for "
                                   "only next to the collar grasp point)", range=(0.0, 1.0)),
        "arms": Param("list", ["left", "right"], "prefixes of the two arms (parts PREFIX_arm, _gripper, _left_pad, ...)"),
        "execute": Param("bool", True, "false: plan the grasps only (perception; e.g. on a replayed recording)"),
        "pre_grasp_m": Param("float", 0.08, "approach distance", range=(0.02, 0.3)),
        "collar_depth_m": Param("float", 0.01, "how far below the collar grasp point the tool centre goes", range=(-0.03, 0.05)),
        "collar_tilt_deg": Param("float", 30.0, "collar approach tilted from vertical, in the cloth plane", range=(0.0, 60.0)),
        "edge_depth_m": Param("float", 0.012, "how far past the edge grasp point the tool centre goes", range=(-0.02, 0.05)),
        "edge_drop_m": Param("float", 0.07, "edge grasp this far below the collar grasp", range=(0.02, 0.3)),
        "position_tol_m": Param("float", 0.01, "a motion that stops this close to its goal counts as arrived", range=(0.0, 0.05)),
        "force_n": Param("float", 30.0, "grip force per finger", range=(1.0, 100.0)),
        "approach_speed_m_s": Param("float", 0.08, "straight-line approach speed", range=(0.005, 0.5)),
        "min_pinch_n": Param("float", 1.0, "each pad's normal force that confirms a pinch", range=(0.0, None)),
        "retries": Param("int", 1, "re-grasps of a hand whose pads do not confirm (reopen, go deeper by 1.5 cm)",
                         range=(0, 3)),
        "confirm_s": Param("float", 1.5, "tactile contact must come this soon after closing", range=(0.1, 10.0)),
        "timeout_s": Param("float", 60.0, "FAILURE if not done by then", range=(1.0, None)),
    }
    outputs = {
        "first_grasp_pose": Port("pose", "collar grasp tool pose X_WT"),
        "second_grasp_pose": Port("pose", "edge grasp tool pose X_WT"),
        "first_arm": Port("str", "prefix of the arm that grasped the collar"),
        "second_arm": Port("str", "prefix of the arm that grasped the edge"),
        "collar_point": Port("vec3", "collar grasp point in world, m"),
        "edge_point": Port("vec3", "edge grasp point in world, m"),
        "collar_mask": Port("image", "H x W bool: the collar mask the plan used"),
        "regrasps": Port("int", "re-grasps needed (pads that did not confirm the first time)"),
        "left_grasp_pose": Port("pose", "grasp pose of the left arm (whichever grasp it made)"),
        "right_grasp_pose": Port("pose", "grasp pose of the right arm"),
    }

    def setup(self, **kwargs: Any) -> None:
        robot = robot_of(self)
        self.camera = robot.part(self.p["camera"], Camera)
        arms = list(self.p["arms"])
        if len(arms) != 2:
            raise VtbtError(f"mask_rcnn_grasp: 'arms' must name two arm prefixes, got {arms!r}")
        self.hands = {}
        for a in arms:
            self.hands[a] = {
                "arm": robot.part(f"{a}_arm", Arm) if self.p["execute"] else None,
                "gripper": robot.part(f"{a}_gripper", Gripper) if self.p["execute"] else None,
                "pads": [robot.part(f"{a}_{s}_pad", TactileSensor) for s in ("left", "right")] if self.p["execute"] else [],
                "lock": None,
            }
            lock = robot.parts.get(f"{a}_cloth_lock")
            if self.p["execute"] and isinstance(lock, ClothLock):
                self.hands[a]["lock"] = lock
        from .model import DEFAULT_WEIGHTS

        self.weights = self.p["weights"] or str(DEFAULT_WEIGHTS)
        _model(self.weights)  # load now (setup), not in the first tick

    # ------------------------------------------------------------------------------ perception
    def plan(self) -> dict[str, Any]:
        from .model import predict

        f = self.camera.capture(depth=True)
        if f.depth_m is None:
            raise VtbtError("camera gave no depth")
        det = predict(_model(self.weights), f.rgb, min(self.p["score_thresh"], self.p["edge_score_thresh"]))
        collar = [(s, m) for lab, s, m in zip(det["labels"], det["scores"], det["masks"])
                  if lab == 1 and s >= self.p["score_thresh"]]
        # an edge is only looked for next to the collar grasp point: a weaker detection will do there
        edges = [m for lab, s, m in zip(det["labels"], det["scores"], det["masks"])
                 if lab == 2 and s >= self.p["edge_score_thresh"]]
        if not collar:
            raise VtbtError("no collar segmented")
        _, cm = max(collar, key=lambda t: t[0])
        edges_W = [backproject(m, f.depth_m, f.K, f.X_WC) for m in edges]
        p1 = collar_grasp_point(backproject(cm, f.depth_m, f.K, f.X_WC), edges_W)
        if p1 is None:
            raise VtbtError(f"no collar grasp point on the segmented collar ({int(cm.sum())} px, "
                            f"{len(edges_W)} edge(s) segmented)")
        p2 = edge_grasp_point(edges_W, p1, self.p["edge_drop_m"])
        if p2 is None:
            raise VtbtError(f"no edge segmented next to the collar grasp point {np.round(p1, 3).tolist()}")
        arms = list(self.p["arms"])
        # the arm on the edge's side of the collar point grasps the edge, coming from outside
        side = 1.0 if p2[1] > p1[1] else -1.0
        y_of = {a: self._arm_y(a) for a in arms}
        second = max(arms, key=lambda a: side * y_of[a])
        first = [a for a in arms if a != second][0]
        away = -1.0 if y_of[first] > p1[1] else 1.0
        X1 = collar_pose(p1 + np.array([0, 0, -self.p["collar_depth_m"]]), away, self.p["collar_tilt_deg"])
        # the edge's cloth may hang twisted: straddle its local normal, come in along the cloth
        near = min(edges_W, key=lambda P: np.min(np.linalg.norm(P - p1, axis=1)) if len(P) else np.inf)
        n = local_normal(near, p2)
        if n is None:
            n = np.array([1.0, 0.0, 0.0])
        a = np.array([-n[1], n[0], 0.0])
        if a @ (p1 - p2) < 0:  # into the gown: toward the collar grasp's side
            a = -a
        X2 = edge_pose(p2 + self.p["edge_depth_m"] * a, a, n)
        return {"p1": p1, "p2": p2, "X1": X1, "X2": X2, "first": first, "second": second, "mask": cm}

    def _arm_y(self, prefix: str) -> float:
        arm = self.hands[prefix]["arm"]
        if arm is not None:
            return float(arm.kinematics.X_WB[1, 3]) if hasattr(arm.kinematics, "X_WB") else float(arm.fk()[1, 3])
        return 1.0 if prefix.startswith("left") else -1.0  # perception only: left arm on +y

    # ------------------------------------------------------------------------------ lifecycle
    def initialise(self) -> None:
        super().initialise()
        self.deadline = self.clock_s() + self.p["timeout_s"]
        self.error = ""
        self.steps: list[tuple[str, Any]] = []
        self.motion = None
        self.wait_until = 0.0
        self.regrasps = 0
        try:
            self.pl = self.plan()
        except VtbtError as e:
            self.error = str(e)
            return
        pl = self.pl
        self.write("collar_point", [float(v) for v in pl["p1"]])
        self.write("edge_point", [float(v) for v in pl["p2"]])
        self.write("first_grasp_pose", pl["X1"])
        self.write("second_grasp_pose", pl["X2"])
        self.write("first_arm", pl["first"])
        self.write("second_arm", pl["second"])
        self.write("collar_mask", pl["mask"])
        for hand, X in ((pl["first"], pl["X1"]), (pl["second"], pl["X2"])):
            if hand in ("left", "right"):
                self.write(f"{hand}_grasp_pose", X)
        if not self.p["execute"]:
            return
        for hand, X in ((pl["first"], pl["X1"]), (pl["second"], pl["X2"])):
            approach = X[:3, 2]  # tool z: the approach direction
            pre = X.copy()
            pre[:3, 3] = X[:3, 3] - self.p["pre_grasp_m"] * approach
            self.steps += [("open", hand), ("joints", (hand, pre)), ("linear", (hand, X)), ("close", hand),
                           ("confirm", (hand, X, pre, self.p["retries"]))]
        self.current: tuple[str, Any] | None = None

    def _start(self, step: tuple[str, Any]) -> None:
        kind, arg = step
        if kind == "open":
            self.motion = self.hands[arg]["gripper"].open()
        elif kind == "joints":
            hand, X = arg
            arm = self.hands[hand]["arm"]
            ik = arm.ik(X)
            if not ik.success:
                raise VtbtError(f"{hand} arm: no IK for the pre-grasp at {np.round(X[:3, 3], 3).tolist()} "
                                f"({ik.position_error_m * 1e3:.1f} mm off)")
            self.motion = arm.move_joints(ik.q, 0.6)
        elif kind == "linear":
            hand, X = arg
            self.motion = self.hands[hand]["arm"].move_linear(X, speed_m_s=self.p["approach_speed_m_s"])
        elif kind == "close":
            self.motion = self.hands[arg]["gripper"].grasp(self.p["force_n"], 0.05)
        elif kind == "confirm":
            self.motion = None
            self.wait_until = self.clock_s() + self.p["confirm_s"]

    def update(self) -> Status:
        if self.error:
            return self.fail(self.error)
        if not self.p["execute"]:
            return Status.SUCCESS
        if self.clock_s() > self.deadline:
            return self.fail(f"timed out after {self.p['timeout_s']:g} s at step {self.current}")
        try:
            while True:
                if self.current is None:
                    if not self.steps:
                        self.write("regrasps", self.regrasps)
                        return Status.SUCCESS
                    self.current = self.steps.pop(0)
                    self._start(self.current)
                kind, arg = self.current
                if kind == "confirm":
                    hand, X, pre, retries = arg
                    frames = [p.read() for p in self.hands[hand]["pads"]]
                    # pads pressing each other feel force too: where the robot reports a cloth hold
                    # (the simulator's pinch lock), that must agree
                    lock = self.hands[hand]["lock"]
                    held = lock is None or lock.state().locked
                    if held and all(fr.contact and fr.normal_force_n >= self.p["min_pinch_n"] for fr in frames):
                        self.current = None
                        continue
                    if self.clock_s() <= self.wait_until:
                        return Status.RUNNING
                    forces = ", ".join(f"{fr.normal_force_n:.2f}" for fr in frames)
                    if retries <= 0:
                        what = "its pads do not pinch cloth" if held else "no cloth between its pads"
                        return self.fail(f"{hand} gripper: {what} (pad normal forces {forces} N)")
                    deeper = X.copy()
                    deeper[:3, 3] += 0.015 * X[:3, 2]  # further along the approach
                    self.steps[:0] = [("open", hand), ("linear", (hand, pre)), ("linear", (hand, deeper)), ("close", hand),
                                      ("confirm", (hand, deeper, pre, retries - 1))]
                    self.regrasps += 1
                    self.current = None
                    continue
                st = self.motion
                if st.state == "running":
                    return Status.RUNNING
                if kind == "close":  # cloth is thin: closing fully on it, or stalling on it, both end here
                    self.current = None
                    continue
                if st.state != "succeeded" and kind in ("joints", "linear"):
                    hand, X = arg
                    err = float(np.linalg.norm(self.hands[hand]["arm"].fk()[:3, 3] - X[:3, 3]))
                    if err > self.p["position_tol_m"]:  # e.g. cloth pressing on a link: close enough goes on
                        return self.fail(f"{hand} {kind}: {st.reason} ({err * 1e3:.0f} mm from the goal)")
                elif st.state != "succeeded":
                    return self.fail(f"{arg} {kind}: {st.reason}")
                self.current = None
        except VtbtError as e:
            return self.fail(str(e))

    def terminate(self, new_status: Status) -> None:
        if new_status is Status.INVALID and self.p["execute"] and self.motion is not None and not self.motion.done:
            for h in self.hands.values():
                h["arm"].stop()
                h["gripper"].stop()
