"""Algorithm 1 of the T-shirt paper (Sec. III-C): find a cloth edge by binary search with touch.

1. With empty fingers, close to ``w - delta``, ``w``, ``w + delta`` and keep the three tactile
   images; ``threshold = min(ssim(T_w, T_w-delta), ssim(T_w, T_w+delta))``: how similar two
   no-cloth images are, self-calibrated on this sensor, this lighting, this noise.
2. While ``|x_right - x_left| > interval``: go to the midpoint, close to ``w``, take ``I_t``;
   ``ssim(I_t, T_w) > threshold`` means nothing between the fingers (``x_left = mid``), otherwise
   cloth (``x_right = mid``); release.
3. ``x_grasp = x_right``: the probe nearest the edge that still holds cloth.

``retreat`` (off by default): after each probe the fingers go back to ``x_left`` before the next:
a hanging shirt that has just been pinched clings to the open fingers and is dragged along with
them (4 cm per 4 cm on the simulated station), while one the fingers have left hangs back free.

``confirm`` (default on) adds one check the paper does not need: x_grasp is probed again (stepping
towards ``x_right`` by the interval while empty), because on a hanging shirt each pinch draws the
edge a little along with the fingers and it may swing back after the last probe.

``hold`` (off by default) makes that confirming probe the grasp: it is made ``grasp_offset_m``
further towards ``x_right`` (so the pad lies on cloth, not half off the edge) and, once it holds
cloth, the fingers stay closed. On the simulated station every release and re-approach moves the
hanging shirt, so a separate grasp after the search would close on a shirt that is no longer
where it was felt.

The calibration is refused (FAILURE) if the pad feels contact at ``x_left``: the threshold is
only meaningful between empty fingers, and a shirt dragged along by an earlier grasp can hang
there.

One deviation, a ``margin`` (default 0.005) subtracted from the threshold: when the empty-pad
images differ only by independent sensor noise, ``min`` of two noise samples still lies above a
third about one time in three, so an empty probe would read as cloth that often. Empty-vs-empty
SSIM scatters by ~0.0006 here; a cloth probe falls to 0.5-0.9.
"""

from __future__ import annotations

from typing import Any, Iterator

import numpy as np

from skills.common.motion import robot_of
from skills.common.poses import pose
from skills.common.stepwise import StepwiseSkill
from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.errors import VtbtError
from vtbt.perception.tactile import ssim
from vtbt.robot.interfaces import Arm, Gripper, TactileSensor


@register_skill("tactile_binary_search_grasp")
class TactileBinarySearchGrasp(StepwiseSkill):
    """Binary-search the cloth edge between ``x_left`` (no cloth) and ``x_right`` (cloth) by
    closing the gripper and comparing tactile images by SSIM (T-shirt paper, Algorithm 1).

    SUCCESS with ``x_grasp`` once the interval is below ``interval_m`` (the gripper is left open
    at the last probe, or closed on the shirt with ``hold``); FAILURE if a motion fails, or if the search ends with no probe ever
    holding cloth when ``verify_right`` is set and ``x_right`` itself senses none.
    """

    params = {
        "arm": Param("str", "arm", "robot part that moves"),
        "gripper": Param("str", "gripper", "robot part that closes"),
        "pad": Param("str", "left_pad", "tactile part used for detection"),
        "close_width_m": Param("float", 0.0008, "w: the probing width, under the cloth's thickness", range=(0.0, 0.1)),
        "delta_frac": Param("float", 0.002, "delta as a fraction of the full opening (the paper: 0.2 %)",
                            range=(0.0, 0.1)),
        "force_n": Param("float", 10.0, "finger force ceiling while probing", range=(0.0, None)),
        "interval_m": Param("float", 0.01, "stop when x_left and x_right are this close (the paper: 1 cm)",
                            range=(1e-4, None)),
        "settle_s": Param("float", 0.3, "wait after closing before the tactile image is taken", range=(0.0, None)),
        "speed_m_s": Param("float", 0.05, "speed along the search line", range=(0.001, 1.0)),
        "verify_right": Param("bool", True, "probe x_right first and fail if it holds no cloth"),
        "margin": Param("float", 0.005, "subtracted from the calibrated threshold (see the module docstring)",
                        range=(0.0, 1.0)),
        "retreat": Param("bool", False, "after each probe go back to x_left before the next, so that each probe finds "
                         "the shirt hanging free (open fingers drag a hanging shirt along)"),
        "confirm": Param("bool", True, "probe x_grasp again at the end, stepping towards x_right while it holds no cloth"),
        "hold": Param("bool", False, "keep the confirming probe closed as the grasp (implies confirm)"),
        "grasp_offset_m": Param("float", 0.0, "hold: the confirming probe this much further towards x_right",
                                range=(0.0, 0.1)),
        "timeout_s": Param("float", 120.0, "FAILURE if the search takes longer", range=(0.0, None)),
    }
    inputs = {
        "x_left": Port("vec3", "a tool position sure to hold no cloth (world, m)"),
        "x_right": Port("vec3", "a tool position sure to hold cloth"),
        "rpy_deg": Port("vec3", "tool orientation along the search line", default=[0.0, 90.0, 0.0]),
    }
    outputs = {
        "x_grasp": Port("vec3", "grasp position next to the edge"),
        "threshold": Port("float", "the self-calibrated SSIM threshold"),
        "probes": Port("int", "closures made while searching"),
    }

    def setup(self, **kwargs: Any) -> None:
        robot = robot_of(self)
        self.arm = robot.part(self.p["arm"], Arm)
        self.grip = robot.part(self.p["gripper"], Gripper)
        self.pad = robot.part(self.p["pad"], TactileSensor)

    # -- the algorithm, as steps that yield while a motion runs (skills/common/stepwise.py) -------
    def _move(self, x: np.ndarray) -> Iterator[None]:
        yield from self.wait(self.arm.move_linear(pose(x, self.rpy), speed_m_s=self.p["speed_m_s"]))

    def _close(self, width: float) -> Iterator[None]:
        yield from self.wait(self.grip.close_to(width, force_n=self.p["force_n"]))
        yield from self.settle(self.p["settle_s"])  # let the gel settle, then the caller reads the pad

    def _release(self) -> Iterator[None]:
        yield from self.wait(self.grip.open())
        if self.p["retreat"]:
            yield from self._move(np.asarray(self.read("x_left"), float))

    def _image(self) -> np.ndarray:
        return self.pad.read().image

    def steps(self) -> Iterator[None]:
        xl, xr = np.asarray(self.read("x_left"), float), np.asarray(self.read("x_right"), float)
        self.rpy = self.read("rpy_deg")
        w = self.p["close_width_m"]
        delta = self.p["delta_frac"] * self.grip.max_width_m
        yield from self.wait(self.grip.open())
        yield from self._move(xl)
        images = {}
        for name, width in (("minus", w - delta), ("w", w), ("plus", w + delta)):  # lines 1-3
            yield from self._close(max(width, 0.0))
            frame = self.pad.read()
            if frame.contact:  # a threshold calibrated on cloth would read every probe as cloth
                raise VtbtError(f"the fingers are not empty at x_left {np.round(xl, 3).tolist()} (the pad presses "
                                f"{frame.normal_force_n:.2f} N): the empty-finger threshold cannot be calibrated there")
            images[name] = frame.image
        T_w = images["w"]
        threshold = min(ssim(T_w, images["minus"]), ssim(T_w, images["plus"])) - self.p["margin"]  # line 4
        self.write("threshold", threshold)
        yield from self.wait(self.grip.open())  # line 5
        probes = 0
        if self.p["verify_right"]:
            yield from self._move(xr)
            yield from self._close(w)
            probes += 1
            if ssim(self._image(), T_w) > threshold:
                raise VtbtError(f"x_right {np.round(xr, 3).tolist()} holds no cloth: the search range is wrong")
            yield from self._release()
        while np.linalg.norm(xr - xl) > self.p["interval_m"] + 1e-9:  # line 6
            mid = 0.5 * (xl + xr)
            yield from self._move(mid)  # line 7
            yield from self._close(w)  # line 8
            probes += 1
            if ssim(self._image(), T_w) > threshold:  # line 9: like the empty pad
                xl = mid
            else:
                xr = mid
            yield from self._release()  # line 14
        if self.p["confirm"] or self.p["hold"]:
            xr, probes = yield from self._confirm(xr, T_w, threshold, probes)
        self.write("x_grasp", xr)  # line 16
        self.write("probes", probes)

    def _confirm(self, x: np.ndarray, T_w: np.ndarray, threshold: float, probes: int) -> Iterator[Any]:
        """Probe x_grasp once more, stepping towards x_right by ``interval_m`` while it is empty: a
        hanging shirt follows the fingers a little, and may have swung back after the last probe.
        With ``hold`` the probe is ``grasp_offset_m`` further in and the one that holds cloth stays
        closed."""
        x0, x_end = np.asarray(self.read("x_left"), float), np.asarray(self.read("x_right"), float)
        along = (x_end - x0) / max(float(np.linalg.norm(x_end - x0)), 1e-9)
        step = along * self.p["interval_m"]
        hold = self.p["hold"]
        if hold:
            x = x + along * self.p["grasp_offset_m"]
        w = self.p["close_width_m"]
        while True:
            yield from self._move(x)
            yield from self._close(w)
            probes += 1
            empty = ssim(self._image(), T_w) > threshold
            if hold and not empty:
                # a probe closes to a width, which squeezes thin cloth only lightly: now grip with the full force
                st = self.grip.grasp(force_n=self.p["force_n"])
                try:
                    yield from self.wait(st)
                except VtbtError:
                    if not st.info.get("closed_empty"):  # closed right up on thin cloth: held all the same
                        raise
                return x, probes
            yield from self._release()
            if not empty:
                return x, probes
            if float(np.dot(x_end - x, step)) <= 1e-9:
                raise VtbtError(f"the edge was lost: no cloth between x_grasp and x_right {np.round(x_end, 3).tolist()}")
            x = x + step

    def stop_motion(self, reason: str) -> None:
        self.arm.stop(reason)
        self.grip.stop()
