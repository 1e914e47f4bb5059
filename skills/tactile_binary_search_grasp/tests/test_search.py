"""Algorithm 1 against MuJoCo cloth: the search converges to the edge on cloths of different widths."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest


ROBOT = Path(__file__).resolve().parents[3] / "robots" / "kinova_gen3_2f85"


def cloth_setup(folder: Path, columns: int) -> float:
    """A cloth hanging from its top row, right edge at x = 0.76 m; returns its left edge's x."""
    width = (columns - 1) * 0.01
    pins = " ".join(str(i * 9 + 8) for i in range(columns))  # the grid's top row
    (folder / "scene.xml").write_text(f"""<mujoco model="cloth_width">
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10" solver="CG" tolerance="1e-6"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.05"/>
    <site name="arm_mount" pos="0 0 0"/>
    <flexcomp name="cloth" type="grid" dim="2" count="{columns} 9 1" spacing="0.01 0.01 0.01"
              pos="{0.76 - width / 2} 0 0.42" euler="90 0 0" radius="0.0008" mass="0.02">
      <contact condim="4" friction="0.8" selfcollide="none" solref="0.004 1"/>
      <edge equality="true"/>
      <pin id="{pins}"/>
    </flexcomp>
  </worldbody>
</mujoco>""")
    (folder / "setup.yaml").write_text(
        f"name: cloth_width\nscene: scene.xml\nrobots:\n  - {{robot: {ROBOT}, mount: arm_mount}}\n")
    return 0.76 - width


@pytest.mark.parametrize("columns", [9, 13, 17])  # 8, 12 and 16 cm wide
def test_search_converges_to_the_edge_within_1cm(columns, tmp_path, vtbt_harness):
    edge = cloth_setup(tmp_path, columns)
    x_left, x_right = [edge - 0.05, 0.0, 0.42], [edge + 0.03, 0.0, 0.42]
    res = vtbt_harness.run_skill("tactile_binary_search_grasp", robot=str(tmp_path),
                                 inputs={"x_left": x_left, "x_right": x_right}, max_time_s=120)
    assert res.status == "SUCCESS", res.reason
    x = np.asarray(res.outputs["x_grasp"])
    assert abs(x[0] - edge) <= 0.01, (x[0], edge)
    assert res.outputs["probes"] == 2 + int(np.ceil(np.log2(0.08 / 0.01)))  # x_right check + halvings + confirming x_grasp
    assert 0.9 < res.outputs["threshold"] < 0.97  # empty-pad images differ only by sensor noise, less the margin


def test_a_range_without_cloth_fails_clearly(tmp_path, vtbt_harness):
    edge = cloth_setup(tmp_path, 9)
    res = vtbt_harness.run_skill("tactile_binary_search_grasp", robot=str(tmp_path),
                                 inputs={"x_left": [edge - 0.06, 0, 0.42], "x_right": [edge - 0.03, 0, 0.42]})
    assert res.status == "FAILURE" and "holds no cloth" in res.reason


def test_cloth_between_the_fingers_at_x_left_refuses_the_calibration(tmp_path, vtbt_harness):
    """A threshold calibrated on cloth would read every probe as cloth and put x_grasp at x_left's end."""
    edge = cloth_setup(tmp_path, 13)
    res = vtbt_harness.run_skill("tactile_binary_search_grasp", robot=str(tmp_path), params={"verify_right": False},
                                 inputs={"x_left": [edge + 0.03, 0.0, 0.42], "x_right": [edge + 0.06, 0.0, 0.42]},
                                 max_time_s=60)
    assert res.status == "FAILURE" and "not empty at x_left" in res.reason, res.reason


def test_retreating_between_probes_finds_the_same_edge(tmp_path, vtbt_harness):
    """With ``retreat`` each probe starts from x_left (as on the hanging shirt); same edge, same probes."""
    edge = cloth_setup(tmp_path, 13)
    res = vtbt_harness.run_skill("tactile_binary_search_grasp", robot=str(tmp_path), params={"retreat": True},
                                 inputs={"x_left": [edge - 0.05, 0.0, 0.42], "x_right": [edge + 0.03, 0.0, 0.42]},
                                 max_time_s=200)
    assert res.status == "SUCCESS", res.reason
    assert abs(res.outputs["x_grasp"][0] - edge) <= 0.01
    assert res.outputs["probes"] == 2 + int(np.ceil(np.log2(0.08 / 0.01)))


def test_hold_ends_closed_on_the_cloth_past_the_edge(tmp_path, vtbt_harness):
    """With ``hold`` the confirming probe, ``grasp_offset_m`` further in, is kept as the grasp: the
    tree's next step feels the cloth in both pads without closing again."""
    edge = cloth_setup(tmp_path, 13)
    tree = {"tree": "search_and_hold", "root": {"sequence": [
        {"skill": "tactile_binary_search_grasp", "name": "search",
         "params": {"hold": True, "grasp_offset_m": 0.01},
         "inputs": {"x_left": [edge - 0.05, 0.0, 0.42], "x_right": [edge + 0.03, 0.0, 0.42]},
         "outputs": {"x_grasp": "{x_grasp}"}},
        {"skill": "cloth_held", "name": "held", "params": {"pads": ["left_pad", "right_pad"], "hold_s": 0.3, "timeout_s": 0.5}},
    ]}}
    res = vtbt_harness.run_tree(tree, robot=str(tmp_path / "setup.yaml"), max_time_s=150)
    assert res.status == "SUCCESS", res.reason
    x = res.blackboard["/x_grasp"][0]
    assert edge - 1e-6 <= x <= edge + 0.02 + 1e-6, (x, edge)  # the last cloth probe (within 1 cm of the edge) + 1 cm
