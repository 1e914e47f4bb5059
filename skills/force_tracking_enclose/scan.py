"""Dataset D (T-shirt paper, Sec. IV-A): shear measured on a grid in the hanger plane.

The region starts at the grasp point and extends leftwards until the shear reaches the sensor's
limit; its lower boundary is 2 cm below the grasp, its upper boundary the hanger - and past the
hanger's free tip (left of ``clear_x_m``), where the enclosing motion lifts the collar over the
tip, up to ``free_top_z_m``. A point the arm cannot reach (held back by the taut shirt or the
hanger) ends its row as the sensor's limit does. The gripper,
holding the shirt, sweeps the grid row by row (serpentine, so each move is one grid step) and a row
ends early where the shear passes ``stop_px``.
"""

from __future__ import annotations

from typing import Any, Iterator

import numpy as np

from vtbt.bt.ports import Param, Port
from vtbt.bt.registry import register_skill
from vtbt.errors import VtbtError

from .behaviour import ForceLimit, ForceTrackingEnclose


@register_skill("tactile_field_scan")
class TactileFieldScan(ForceTrackingEnclose):
    """Sweep a grid relative to ``x_grasp`` and record (position, shear) pairs: the dataset D."""

    params = {
        "arm": Param("str", "arm", "robot part that moves"),
        "pad": Param("str", "left_pad", "tactile part whose shear is recorded"),
        "rpy_deg": Param("vec3", [0.0, 0.0, 0.0], "tool orientation held through the sweep"),
        "plane_y": Param("float", 0.0, "the plane swept (world y, m): the one the task walks in", range=(None, None)),
        "step_m": Param("float", 0.01, "grid spacing (the paper: 1 cm)", range=(0.002, 0.1)),
        "left_m": Param("float", 0.3, "how far left of the grasp the grid may reach", range=(0.0, 1.0)),
        "below_m": Param("float", 0.02, "lower boundary below the grasp", range=(0.0, 0.5)),
        "top_z_m": Param("float", 0.64, "upper boundary: the hanger's lowest point (world z)", range=(None, None)),
        "clear_x_m": Param("float", -1.0e9, "left of this world x (past the free tip) rows may rise above the hanger",
                           range=(None, None)),
        "free_top_z_m": Param("float", -1.0e9, "upper boundary left of clear_x_m (world z)", range=(None, None)),
        "stop_px": Param("float", 10.0, "a row ends where the shear passes this (the sensor's limit)",
                         range=(0.0, None)),
        "force_limit_px": Param("float", 14.0, "abort above this (the pad's saturation)", range=(0.0, None)),
        "shear_limit_n": ForceTrackingEnclose.params["shear_limit_n"],
        "shear_from": ForceTrackingEnclose.params["shear_from"],
        "speed_m_s": Param("float", 0.05, "speed between grid points", range=(0.001, 0.5)),
        "settle_s": Param("float", 0.1, "wait at each point before reading the pad", range=(0.0, None)),
        "timeout_s": Param("float", 900.0, "FAILURE if the sweep takes longer", range=(0.0, None)),
    }
    inputs = {"x_grasp": Port("vec3", "where the shirt was grasped (world, m)")}
    outputs = {
        "X": Port("list", "grid points visited, (dx, dz) relative to the grasp (m)"),
        "F": Port("list", "shear proxy at each (px)"),
    }

    @classmethod
    def params_problems(cls, params: dict[str, Any]) -> list[tuple[str, str]]:
        return []  # none of the walk's tracking params

    def watch(self) -> None:
        """Nothing between the grid points: the scan reads (and limits) the shear at each point it records."""

    def setup(self, **kwargs: Any) -> None:
        self._parts()  # no demonstration and no field: the scan is what makes them

    def steps(self) -> Iterator[None]:
        self.origin = np.asarray(self.read("x_grasp"), float)
        h = self.p["step_m"]
        nx = int(round(self.p["left_m"] / h))
        top = max(self.p["top_z_m"], self.p["free_top_z_m"])
        rows = np.arange(-self.p["below_m"], top - self.origin[2] + 1e-9, h)
        self.X: list[list[float]] = []
        self.Fs: list[list[float]] = []
        reach = nx
        for r, dz in enumerate(rows):
            first = 0  # above the hanger only the columns past its free tip
            if self.origin[2] + dz > self.p["top_z_m"] + 1e-9:
                first = int(np.ceil((self.origin[0] - self.p["clear_x_m"]) / h - 1e-9))
            if first > reach:
                continue
            cols = range(first, reach + 1) if r % 2 == 0 else range(reach, first - 1, -1)
            for i in cols:
                x = np.array([-i * h, dz])
                try:
                    yield from self._go(x)
                except ForceLimit:
                    raise
                except VtbtError:  # the arm could not get there (the taut shirt, the hanger): the region ends
                    if r % 2 == 0:
                        reach = max(first, i - 1)
                        break
                    continue
                self.X.append([float(v) for v in x])
                self.Fs.append([float(v) for v in self.F])
                if r % 2 == 0 and np.linalg.norm(self.F) > self.p["stop_px"]:
                    reach = i  # the sensor's limit: the region ends here, and the row back starts here
                    break

    def finished(self, ok: bool) -> None:
        self.write("X", getattr(self, "X", []))
        self.write("F", getattr(self, "Fs", []))
