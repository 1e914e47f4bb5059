"""The enclosing motion (T-shirt paper, Sec. III-D/E and IV-C): the arm, holding the shirt, walks a
trajectory in a plane parallel to the hanger's, one waypoint at a time, and reads the pad's shear at each.

Three ways to choose the next waypoint, one skill so that all three see the same robot, the same
sensor and the same safety limit:

- ``tracking`` (the paper's method, Algorithm 2): the demonstration's trajectory shifted by ``w``,
  re-optimised after each measurement through the online-corrected tactile field (model.py).
- ``fixed``: the demonstration's trajectory as it is, relative to the grasp (the paper's nominal
  baseline).
- ``gradient``: local exploration (the paper's Sec. IV-C baseline): at each waypoint step +-1 cm
  along both plane axes, estimate dF/dx from the four readings, and correct the shift by the
  least-squares step that would bring the force to the demonstration's.

Forces are the paper's proxy: the mean marker displacement over the 7 x 9 grid (pixels, image axes
of a pad held at a fixed orientation). A reading above ``force_limit_px`` stops the arm at once
and fails: the shirt, hanger and gel must never be overloaded.
"""

from __future__ import annotations

from typing import Any, Iterator

import numpy as np

from skills.common.motion import robot_of, settling, settling_params
from skills.common.poses import pose
from skills.common.stepwise import StepwiseSkill
from vtbt.bt.ports import REQUIRED, Param, Port
from vtbt.bt.registry import register_skill
from vtbt.errors import VtbtError
from vtbt.robot.interfaces import Arm, TactileSensor

from .clearance import back_off, clear_of_arm, clear_of_segment
from .demo import SHEAR_SOURCES, anchored, demo_grasp, read_demo, shear_source, shear_unit
from .model import ForceTracker


def plane_force(frame: Any, source: str = "markers") -> np.ndarray:
    """The shear the walk tracks, in the pad image's (u, v) axes: the paper's proxy, the mean marker
    displacement (px), or the sensor's own shear force estimate (N). The mean under-reads once
    markers reach their displacement limit, as they do where the shirt covers little of the gel
    (measured on the bench's run 0: 7.1 px against 11.8 N one waypoint before the shirt slipped out)."""
    if source == "sensor":
        return np.asarray(frame.shear_force_n, float)
    return np.asarray(frame.marker_disp_px, float).mean(axis=0)


class ForceLimit(VtbtError):
    """The shear passed the configured limit: the arm was stopped."""


def tracker_options(params: dict[str, Any]) -> dict[str, Any]:
    """ForceTracker's keyword arguments from the skill's params (a tree node's, defaults filled in):
    one mapping for the skill and for the benchmark that times it."""
    get = ForceTrackingEnclose.filled_params(params).__getitem__

    above, below = float(get("above_px")), float(get("below_px"))
    return {"affine": bool(get("affine")), "min_force_n": float(get("min_force_px")),
            "informative_only": bool(get("fit_informative_only")), "count_expected": bool(get("count_expected")),
            "prior_points": float(get("prior_points")),
            "horizon": int(get("horizon")), "max_step_m": float(get("max_step_m")), "forget": float(get("forget")),
            "max_shift_m": float(get("max_shift_m")), "above_px": None if above < 0 else above,
            "below_px": None if below < 0 else below,
            "w0": np.asarray(get("offset_m"), float), "proper_only": bool(get("proper_fit_only")),
            "downhill_only": bool(get("downhill_only")),
            "bounds": None if int(get("shift_bounds_from")) < 0 else (int(get("shift_bounds_from")),
                                                                     np.asarray(get("shift_lo_m"), float),
                                                                     np.asarray(get("shift_hi_m"), float))}


@register_skill("force_tracking_enclose")
class ForceTrackingEnclose(StepwiseSkill):
    """Walk the enclosing trajectory from ``x_grasp`` while reading the pad's shear.

    SUCCESS at the trajectory's end (the gripper still closed: releasing is the tree's step);
    FAILURE if a motion fails, the force limit is exceeded, or on timeout.
    """

    params = {
        "arm": Param("str", "arm", "robot part that moves"),
        "pad": Param("str", "left_pad", "tactile part whose shear is tracked"),
        "method": Param("str", "tracking", "tracking (Algorithm 2), fixed (nominal) or gradient (local exploration)",
                        choices=("tracking", "fixed", "gradient")),
        "demo": Param("str", REQUIRED, "demonstration file (vtbt collect tshirt-demo): X_d, F_d"),
        "field": Param("str", "", "tactile field N_o (vtbt train tactile-field); tracking only"),
        "offset_m": Param("vec2", [0.0, 0.0], "walk the trajectory shifted by this (dx, dz; m): fixed walks it so (dataset "
                          "D is collected along shifted copies of the demonstration); tracking starts Eq. 4's shift w "
                          "from it (a second walk that must stretch the collar further than the first)"),
        "reach": Param("float", 1.0, "the demonstration's path stretched by this along x about the grasp (its shear "
                       "profile kept per waypoint): a walk again that must draw the collar further out than the "
                       "first, where the collar's end lagged the pinch too far to pass the free tip", range=(0.5, 2.0)),
        "anchor": Param("vec2", [0.0, 0.0], "how much of the distance (x, z) from the demonstration's grasp to "
                        "this one the path makes up over its first anchor_m: 0, the demonstration's path relative to "
                        "this grasp; 1, from there on where the demonstration's ran (the hanger does not move with the "
                        "grasp: a search line 1.25 cm lower otherwise tops out 1.25 cm lower); needs the "
                        "demonstration's grasp (vtbt collect tshirt-demo records it)"),
        "anchor_m": Param("float", 0.3, "the path length over which anchor makes up the distance", range=(0.0, None)),
        "affine": Param("bool", False, "Eq. 4 with a full affine M instead of M = I"),
        "min_force_px": Param("float", 0.2, "tracking: Eq. 3 starts once 6 readings exceed this (the paper: 0.2)",
                              range=(0.0, None)),
        "fit_informative_only": Param("bool", False, "tracking: Eq. 3 fits only the readings above min_force_px, and "
                                      "the path is not shifted before there are 6 of them (the paper shifts it through "
                                      "the uncorrected field meanwhile)"),
        "proper_fit_only": Param("bool", False, "tracking: Eq. 4 moves the path only through a corrected field that "
                                 "keeps N_o's orientation (det A > 0): a fit that mirrors it describes another contact "
                                 "than D's, not a stiffer, softer or offset shirt (the paper moves it through any fit)"),
        "downhill_only": Param("bool", False, "tracking: the shift takes a step only where the corrected field "
                               "predicts the step itself tracks better than staying (Eq. 4's optimum may lie across a "
                               "ridge of the field, walked to at max_step_m a waypoint; the paper goes straight there)"),
        "count_expected": Param("bool", False, "tracking: a reading also counts as evidence for Eq. 3 where the field "
                                "expected more than min_force_px (a shirt that pulls less than the field reads little "
                                "there; the paper counts readings only)"),
        "prior_points": Param("float", 0.0, "tracking: ridge of Eq. 3 towards the uncorrected field, worth this many "
                              "readings (0: the paper's plain least squares)", range=(0.0, None)),
        "horizon": Param("int", 0, "tracking: Eq. 4 over this many next waypoints (0: all that remain, the paper)",
                         range=(0, None)),
        "max_step_m": Param("float", 0.01, "tracking: the most the shift may change per waypoint", range=(1e-4, 0.1)),
        "max_shift_m": Param("float", 0.1, "tracking: the most the shift may reach in each axis (keep it where D "
                             "has samples: beyond, the field extrapolates)", range=(1e-3, 0.5)),
        "shift_bounds_from": Param("int", -1, "tracking: from this waypoint on, Eq. 4's shift w stays within shift_lo_m "
                                   "and shift_hi_m - a task constraint the tracking may not trade away (the medium's "
                                   "lift past and over the free tip may reach further, never less far); before it the "
                                   "range narrows by max_step_m per waypoint (-1: off, the paper)", range=(-1, None)),
        "shift_lo_m": Param("vec2", [0.0, 0.0], "tracking: the least shift (dx, dz; m) from shift_bounds_from on"),
        "shift_hi_m": Param("vec2", [0.0, 0.0], "tracking: the most shift (dx, dz; m) from shift_bounds_from on"),
        "above_px": Param("float", -1.0, "tracking: if >= 0, Eq. 4 moves the path only where it would pull harder "
                          "than the demonstration by more than this (px); -1: both ways, the paper", range=(-1.0, None)),
        "below_px": Param("float", -1.0, "tracking, with above_px: if >= 0, Eq. 4 also moves the path where it would "
                          "pull less than the demonstration by more than this (a dead band: a path moved in to pull "
                          "less comes back when the shirt then pulls much less); -1: a moved path stays",
                          range=(-1.0, None)),
        "forget": Param("float", 1.0, "tracking: Eq. 3 weighs each reading this much less per newer one (1: all "
                        "alike, the paper)", range=(0.05, 1.0)),
        "rebase": Param("bool", False, "tracking and gradient: compare the shear with the demonstration's relative to "
                        "the grasp - each reading is shifted by what the demonstration read at the grasp minus what "
                        "this grasp reads there (a pinch that presses the gel unevenly offsets every reading; the "
                        "limit and the recorded forces stay the pad's own)"),
        "rise_px": Param("float", 0.0, "tracking: a step over which the shear would rise by more than this (the last "
                         "reading's rise per metre, extrapolated) is walked in pieces, each read and given to Eq. 3 "
                         "before the next: a shirt that stiffens faster than the field expects is corrected on the "
                         "way, not after the limit (0: whole steps, the paper)", range=(0.0, None)),
        "min_piece_m": Param("float", 0.005, "tracking: the shortest piece of a step (rise_px)", range=(1e-4, 0.1)),
        "rpy_deg": Param("vec3", [0.0, 0.0, 0.0], "tool orientation held through the motion"),
        "plane_y": Param("float", 0.0, "the walk's plane (world y, m; the paper walks in the hanger's): the shirt hangs "
                         "only if the collar's back layer passes behind the free tip and its front layer in front, "
                         "so a station may walk a little behind the hanger plane", range=(None, None)),
        "speed_m_s": Param("float", 0.05, "speed between waypoints", range=(0.001, 0.5)),
        "settle_s": Param("float", 0.15, "wait at each waypoint before reading the pad", range=(0.0, None)),
        **settling_params(),
        "force_limit_px": Param("float", 10.0, "abort above this shear (shear_from's unit)", range=(0.0, None)),
        "shear_limit_n": Param("float", 0.0, "also stop where the pad's own shear force estimate passes this (N), "
                               "whatever the tracked shear reads: the mean marker displacement under-reads a pull "
                               "once the markers saturate, so a pull that overloads the pinch or the gel can read "
                               "under force_limit_px (0: off)", range=(0.0, None)),
        "watch_limit": Param("bool", True, "watch force_limit_px at the pad's own rate during every move and pause too, "
                             "stopping the arm where the next frame, rising as the last did, would pass it (false: "
                             "only at the waypoints' readings, and one step can overshoot it: 13.5 -> 20.8 px measured)"),
        "shear_from": Param("str", "markers", "the shear tracked and limited: markers, the paper's mean marker "
                            "displacement (px), or sensor, the pad's own shear force estimate (N; the mean "
                            "under-reads once markers reach their limit); the demonstration and the field must "
                            "be read the same way", choices=SHEAR_SOURCES),
        "clearance_m": Param("float", 0.0, "keep every waypoint this far from the hanger's free arm (hanger_centre to "
                             "free_tip) in the walk's plane, pushing it out round the arm where the path relative to "
                             "the grasp comes nearer (0: walk the path wherever it runs)", range=(0.0, 0.2)),
        "palm_m": Param("vec2", [0.0, 0.0], "the gripper's palm behind the tool point, from and to (m along the tool's "
                        "axis; the 2F-140's 0.05 to 0.15), kept palm_clearance_m from the free arm too: the tool point goes "
                        "under the arm, or over it, until it is ([0, 0]: none; needs hanger_centre and free_tip)"),
        "palm_clearance_m": Param("float", 0.05, "how far palm_m keeps the palm's axis from the free arm's (the 2F-140's "
                                  "palm is 3.5 cm thick either side, the hanger's wire 0.7)", range=(0.0, 0.2)),
        "fingers_m": Param("vec2", [0.0, 0.0], "the fingers along the tool's axis, from behind the tool point to ahead "
                           "of it (m; the 2F-140's 0.05 and 0.01), kept hook_clearance_m from the hanger's hook"),
        "hook_clearance_m": Param("float", 0.0, "keep fingers_m this far from the hook's stem (hanger_centre to hook_top, "
                                  "its axis; the wire is 0.5 cm in radius): a waypoint that comes nearer is drawn back along "
                                  "the tool's axis until it is (0: off)", range=(0.0, 0.2)),
        "explore_m": Param("float", 0.01, "gradient: exploration step", range=(1e-4, 0.1)),
        "damping_px_per_m": Param("float", 50.0, "gradient: damping of the least-squares step", range=(0.0, None)),
        "timeout_s": Param("float", 120.0, "FAILURE if the motion takes longer", range=(0.0, None)),
    }
    inputs = {
        "x_grasp": Port("vec3", "where the shirt was grasped (world, m): the trajectory is relative to it"),
        "hanger_centre": Port("vec3", "the hanger's centre (world, m): with free_tip, the arm clearance_m keeps clear "
                              "of", default=None),
        "free_tip": Port("vec3", "the tip of the hanger's free arm (world, m)", default=None),
        "hook_top": Port("vec3", "the top of the hanger's hook (world, m): with hanger_centre, the stem "
                         "hook_clearance_m keeps the fingers clear of", default=None),
    }
    outputs = {
        "trajectory": Port("list", "waypoints reached, world (x, z) in the walk's plane"),
        "forces": Port("list", "shear proxy measured at each waypoint (px)"),
        "peak_force_px": Port("float", "largest shear proxy seen"),
        "peak_shear_n": Port("float", "largest shear force the pad itself estimated (N), at the same readings: "
                             "where the markers saturate the proxy under-reads it"),
        "forces_n": Port("list", "the pad's own shear force estimate (N) at each waypoint's reading, beside forces"),
        "x_end": Port("vec3", "the last waypoint reached (world, m): where the shirt is let go"),
        "stopped_by": Port("str", "why the walk ended: end (its last waypoint), force_limit, held_back (the arm did "
                           "not settle at a waypoint: the shirt held it back, or something blocks it), motion (another "
                           "motion fault: wrench or joint limits), timeout, or halted (by a guard beside it)"),
    }

    @classmethod
    def params_problems(cls, params: dict[str, Any]) -> list[tuple[str, str]]:
        if not 0 <= params["palm_m"][0] <= params["palm_m"][1]:
            return [("palm_m", f"{list(params['palm_m'])}: from and to behind the tool point, from <= to")]
        if min(params["fingers_m"]) < 0:
            return [("fingers_m", f"{list(params['fingers_m'])}: how far behind and how far ahead of the tool point, "
                                  f"both >= 0")]
        if params["shift_bounds_from"] >= 0 and not all(a <= b for a, b in zip(params["shift_lo_m"], params["shift_hi_m"])):
            return [("shift_lo_m", f"{list(params['shift_lo_m'])}: each axis at most shift_hi_m's "
                                   f"{list(params['shift_hi_m'])}")]
        if params["below_px"] >= 0 and params["above_px"] < 0:
            return [("below_px", "needs above_px >= 0 (with above_px -1 the paper's Eq. 4 already moves the path both "
                                 "ways, so the dead band would be ignored)")]
        return []

    def _parts(self) -> None:
        """The arm that walks and the pad that feels (shared with the dataset scan)."""
        robot = robot_of(self)
        self.arm = robot.part(self.p["arm"], Arm)
        self.pad = robot.part(self.p["pad"], TactileSensor)

    def setup(self, **kwargs: Any) -> None:
        self._parts()
        self.X_d, self.F_d, meta = read_demo(self.p["demo"])
        made = shear_source(meta)
        if self.p["method"] != "fixed" and made != self.p["shear_from"]:
            raise VtbtError(f"node '{self.name}' (force_tracking_enclose): the demonstration {self.p['demo']} was read "
                            f"with shear from {made}, the walk reads shear_from {self.p['shear_from']}")
        self.X_d = self.X_d * np.array([self.p["reach"], 1.0])
        self.anchor = np.asarray(self.p["anchor"], float)
        self.demo_grasp = demo_grasp(self.p["demo"], meta) if self.anchor.any() else None
        if self.anchor.any() and self.demo_grasp is None:
            raise VtbtError(f"node '{self.name}' (force_tracking_enclose): anchor needs the demonstration's grasp, "
                            f"which {self.p['demo']} does not record (x_grasp)")
        axis = pose(np.zeros(3), self.p["rpy_deg"])[:3, 2][[0, 2]]  # the tool's axis: the palm lies behind it
        self.palm = [-d * axis for d in self.p["palm_m"]] if any(self.p["palm_m"]) else None
        self.axis = axis
        self.fingers = [-self.p["fingers_m"][0] * axis, self.p["fingers_m"][1] * axis]
        arm, stem = ("free_tip", "the free arm it keeps clear of"), ("hook_top", "the hook's stem")
        for key, (end, what) in (("clearance_m", arm), ("palm_m", arm), ("hook_clearance_m", stem)):
            if np.any(self.p[key]) and not all(self.wired(k) for k in ("hanger_centre", end)):
                raise VtbtError(f"node '{self.name}' (force_tracking_enclose): {key} {self.p[key]} needs inputs "
                                f"hanger_centre and {end} ({what})")
        self.field = None
        if self.p["method"] == "tracking":
            if not self.p["field"]:
                raise VtbtError("force_tracking_enclose: method 'tracking' needs param 'field' (vtbt train tactile-field)")
            from .train import field_card, load_field

            if np.abs(self.p["offset_m"]).max() > self.p["max_shift_m"]:
                raise VtbtError(f"node '{self.name}' (force_tracking_enclose): offset_m {list(self.p['offset_m'])} is "
                                f"beyond max_shift_m {self.p['max_shift_m']:g}: Eq. 4 would clip it at its first step")

            self.field = load_field(self.p["field"])
            made = field_card(self.p["field"]).get("shear_from", "markers")
            if made != self.p["shear_from"]:
                raise VtbtError(f"node '{self.name}' (force_tracking_enclose): the field {self.p['field']} was trained on "
                                f"shear read from {made}, the walk reads shear_from {self.p['shear_from']}")

    def initialise(self) -> None:
        self.visited: list[list[float]] = []
        self.forces: list[list[float]] = []
        self.forces_n: list[float] = []
        self.F_n = 0.0  # the pad's own estimate (N) at the reading self.F is from
        self.peak = 0.0
        self.peak_n = 0.0
        self.why = ""  # set where a step fails: what stopped_by reports
        self._watched: tuple[float, float, float] | None = None  # the last frame watch() saw: (stamp, shear, N)
        super().initialise()

    # -- motion helpers ------------------------------------------------------------------------
    def _world(self, x: np.ndarray) -> np.ndarray:
        return np.array([self.origin[0] + x[0], self.p["plane_y"], self.origin[2] + x[1]])

    def _go(self, x: np.ndarray) -> Iterator[None]:
        """Move to plane point ``x`` (relative to the grasp), settle, read the pad: self.F. (The dataset
        scan has no waypoint params: a point of D must be where it says, so its moves are strict.)"""
        st = self.arm.move_linear(pose(self._world(x), self.p["rpy_deg"]), speed_m_s=self.p["speed_m_s"], **settling(self.p))
        try:
            yield from self.wait(st)
        except VtbtError:
            self.why = "held_back" if st.info.get("unsettled") else "motion"
            raise
        yield from self.settle(self.p["settle_s"])
        frame = self.pad.read()
        self.F = plane_force(frame, self.p["shear_from"])
        values = self._note(frame, self.F)
        self.F_n = values[1]
        for value, limit, unit, what in self._limits(values):
            if value > limit:
                self._stop_at_limit(x, f"{what} {value:.2f} {unit} over the limit {limit:g} {unit}: stopped")

    def _note(self, frame: Any, F: np.ndarray) -> tuple[float, float]:
        """The reading's tracked shear and the pad's own force estimate (N), kept in the peaks."""
        mag, mag_n = float(np.linalg.norm(F)), float(np.linalg.norm(frame.shear_force_n))
        self.peak, self.peak_n = max(self.peak, mag), max(self.peak_n, mag_n)
        return mag, mag_n

    def _limits(self, values: tuple[float, float], rises: tuple[float, float] = (0.0, 0.0)) -> Iterator[tuple]:
        """(value, limit, unit, what) per limit watched, each value raised by its rise: the tracked
        shear's force_limit_px, and shear_limit_n on the pad's estimate where it is set."""
        yield values[0] + rises[0], self.p["force_limit_px"], shear_unit(self.p["shear_from"]), "shear"
        if self.p["shear_limit_n"] > 0:
            yield values[1] + rises[1], self.p["shear_limit_n"], "N", "the pad's shear force estimate"

    def _stop_at_limit(self, x: np.ndarray, why: str) -> None:
        """Stop the arm, keep the reading where it stopped (``x``, relative to the grasp: where the
        limit was reached is what D most needs to know) and fail with ``why``."""
        self.arm.stop("force limit")
        self.why = "force_limit"
        self._record(x)
        raise ForceLimit(why)

    def watch(self) -> None:
        if not self.p["watch_limit"]:
            return
        frame = self.pad.read()
        if self._watched is not None and frame.stamp_s == self._watched[0]:
            return  # no new frame since the last tick
        F = plane_force(frame, self.p["shear_from"])
        values = self._note(frame, F)
        rises = (0.0, 0.0) if self._watched is None else tuple(max(v - w, 0.0) for v, w in zip(values, self._watched[1:]))
        self._watched = (frame.stamp_s, *values)
        for (value, limit, unit, what), now, rise in zip(self._limits(values, rises), values, rises):
            if value > limit:
                self.F, self.F_n = F, values[1]
                X = self.arm.state().X_WT
                self._stop_at_limit(np.array([X[0, 3] - self.origin[0], X[2, 3] - self.origin[2]]),
                                    f"{what} {now:.2f} {unit}, rising {rise:.2f} {unit} a frame, would pass the limit "
                                    f"{limit:g} {unit} by the next frame: stopped between waypoints")

    def _record(self, x: np.ndarray) -> None:
        self.visited.append([float(v) for v in self._world(x)[[0, 2]]])
        self.forces.append([float(v) for v in self.F])
        self.forces_n.append(float(self.F_n))

    def _clear(self, x: np.ndarray) -> np.ndarray:
        """``x`` (relative to the grasp) pushed clear of the hanger: the tool point off the free arm by
        clearance_m, the fingers off the hook by hook_clearance_m, then the palm off the free arm by
        palm_clearance_m (each as it is where that is off)."""
        if self.keep_out is not None:
            x = clear_of_segment(x, *self.keep_out, self.p["clearance_m"])
        if self.hook is not None:  # before the palm: its move is up or down, along the upright stem, not back to it
            x = back_off(x, *self.hook, self.p["hook_clearance_m"], *self.fingers, self.axis)
        if self.palm is not None:
            x, self.arm_side = clear_of_arm(x, *self.keep_out, self.p["palm_clearance_m"], *self.palm, self.arm_side)
        return x

    def _in_plane(self, key: str) -> np.ndarray:
        """An input point of the hanger in the walk's plane, relative to the grasp."""
        return np.asarray(self.read(key), float)[[0, 2]] - self.origin[[0, 2]]

    def _keep_out(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The free arm in the walk's plane, relative to the grasp: (centre, tip), or None with neither
        clearance_m nor palm_m."""
        if self.p["clearance_m"] <= 0 and self.palm is None:
            return None
        return self._in_plane("hanger_centre"), self._in_plane("free_tip")

    # -- the three ways of choosing the next waypoint -------------------------------------------
    def steps(self) -> Iterator[None]:
        self.origin = np.asarray(self.read("x_grasp"), float)
        self.keep_out = self._keep_out()
        self.hook = None  # the hook's stem: (centre, top)
        if self.p["hook_clearance_m"] > 0:
            self.hook = (self._in_plane("hanger_centre"), self._in_plane("hook_top"))
        self.arm_side = 0  # the side of the arm the last waypoint was moved to (clear_of_arm)
        X_d = self.X_d
        if self.demo_grasp is not None:
            X_d = anchored(X_d, (self.demo_grasp - self.origin[[0, 2]]) * self.anchor, self.p["anchor_m"])
        method = self.p["method"]
        tracker = ForceTracker(self.field, X_d, self.F_d, **tracker_options(self.p)) if method == "tracking" else None
        offset = np.asarray(self.p["offset_m"], float) if method != "gradient" else np.zeros(2)
        x = self._clear(X_d[0] + offset)
        w = np.zeros(2)
        for t in range(len(X_d)):
            yield from self._go(x)
            self._record(x)
            if t == 0:
                self.base = self.F - self.F_d[0] if self.p["rebase"] else np.zeros(2)
            if t + 1 == len(X_d):
                break
            if method == "fixed":
                x = X_d[t + 1] + offset
            elif method == "tracking":
                x = yield from self._approach(tracker, t, x, tracker.next_waypoint(t, x, self.F - self.base))
            else:
                target = yield from self._gradient_step(x, self.F_d[t + 1])
                w = w + np.clip(target - X_d[t + 1] - w, -0.02, 0.02)  # no more than 2 cm a step
                x = X_d[t + 1] + w
            x = self._clear(x)  # Eq. 3 is given the point walked: its reading was taken there

    def _approach(self, tracker: ForceTracker, t: int, x: np.ndarray, target: np.ndarray) -> Iterator[Any]:
        """Walk from ``x`` towards waypoint ``t + 1`` in pieces while the shear rises fast (rise_px):
        each piece's reading goes to Eq. 3 and the waypoint is planned again from there."""
        rise = self.p["rise_px"]
        while rise > 0 and len(self.forces) >= 2:
            step = float(np.linalg.norm(target - x))
            moved = float(np.linalg.norm(np.subtract(self.visited[-1], self.visited[-2])))
            gain = float(np.linalg.norm(self.forces[-1]) - np.linalg.norm(self.forces[-2]))
            if moved < 1e-6 or gain <= 0:
                break
            pieces = min(int(np.ceil(gain / moved * step / rise)), int(step // self.p["min_piece_m"]))
            if pieces <= 1:
                break
            x = self._clear(x + (target - x) / pieces)
            yield from self._go(x)
            self._record(x)
            tracker.observe(x, self.F - self.base)
            target = tracker.replan(t)
        return target

    def _gradient_step(self, x: np.ndarray, F_goal: np.ndarray) -> Iterator[Any]:
        """Probes +-explore_m along both axes (4; each kept clear of the free arm); the local linear model
        F(x) ~ F + J (x' - x) fitted to them (central differences where none was moved), and the point
        where it gives the next desired force (least squares)."""
        h = self.p["explore_m"]
        probes, felt = [], []
        for k in range(2):
            for sign in (1.0, -1.0):
                p = self._clear(x + sign * h * np.eye(2)[k])
                yield from self._go(p)
                probes.append(p - x)
                felt.append(self.F.copy())
        design = np.c_[np.ones(4), np.array(probes)]
        J = np.linalg.lstsq(design, np.array(felt), rcond=None)[0][1:].T
        yield from self._go(x)  # back, and a fresh reading
        # damped least squares: a direction the pad barely feels gets no wild step
        lam = (self.p["damping_px_per_m"]) ** 2
        step = J.T @ np.linalg.solve(J @ J.T + lam * np.eye(2), F_goal - (self.F - self.base))
        return x + step

    def stop_motion(self, reason: str) -> None:
        self.arm.stop(reason)

    def finished(self, ok: bool) -> None:
        if self.visited:
            self.write("x_end", [self.visited[-1][0], self.p["plane_y"], self.visited[-1][1]])
        self.write("trajectory", self.visited)
        self.write("forces", self.forces)
        self.write("forces_n", self.forces_n)
        self.write("peak_force_px", self.peak)
        self.write("peak_shear_n", self.peak_n)
        self.write("stopped_by", "end" if ok else self.why or ("timeout" if self.timed_out else "halted"))
