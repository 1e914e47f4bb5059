"""The T-shirt hanging station (issue 5): the shirts' meshes, the shipped scenes and start states."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from vtbt.backends.mujoco.garments import SHIRTS, Hanger, clamped_vertices, scene_xml, setup_yaml, shirt_mesh
from vtbt.perception.enclosure import arm_enclosure, safety_margin

STATION = Path(__file__).resolve().parents[1] / "robots" / "tshirt_hanging"


@pytest.mark.parametrize("name", list(SHIRTS))
def test_shipped_scene_is_what_the_generator_writes(name):
    shirt = SHIRTS[name]
    assert (STATION / f"scene_{name}.xml").read_text() == scene_xml(shirt)
    setup = STATION / ("setup.yaml" if name == "medium" else f"{name}.yaml")
    assert setup.read_text() == setup_yaml(shirt, f"scene_{name}.xml")
    assert (STATION / f"start_{name}.npz").is_file()


@pytest.mark.parametrize("name", list(SHIRTS))
def test_each_start_state_is_at_rest(name):
    """Restored as it was made (without an episode's nudge), one more second moves 95 % of the cloth's
    vertices less than 5 mm: the task must not search a shirt that is still falling open (before the
    start states waited for rest, soft small's moved up to 8 cm in that second, stiff large's 2 cm)."""
    import mujoco

    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.backends.mujoco.garments import cloth_moved

    b = MujocoBackend(robot=str(STATION / ("setup.yaml" if name == "medium" else f"{name}.yaml")))
    b.episode_module = None
    b.start(0)
    state = np.load(STATION / f"start_{name}.npz")
    b.data.qpos[:], b.data.qvel[:] = state["qpos"], state["qvel"]
    mujoco.mj_forward(b.model, b.data)
    moved = cloth_moved(b, 1.0, share=0.95)
    assert moved < 0.005, f"{name}: 5 % of the vertices moved {100 * moved:.1f} cm or more in 1 s"


def boundary_edges(tris: np.ndarray) -> set[tuple[int, int]]:
    count = Counter(tuple(sorted(e)) for t in tris for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])))
    return {e for e, n in count.items() if n == 1}


def test_the_neckline_is_a_closed_boundary_loop_and_the_seams_are_closed():
    shirt = SHIRTS["medium"]
    mesh = shirt_mesh(shirt, Hanger())
    loop = mesh.neckline(shirt)
    edges = {tuple(sorted((loop[i], loop[(i + 1) % len(loop)]))) for i in range(len(loop))}
    boundary = boundary_edges(mesh.triangles)
    assert edges <= boundary  # the collar is an edge of the cloth all the way round
    # every other boundary edge is the hem (bottom row): sides and shoulders are sewn
    bottom = {mesh.vertex(c, shirt.rows - 1, layer) for c in range(shirt.columns) for layer in "fb"}
    assert all(a in bottom and b in bottom for a, b in boundary - edges)
    assert len(loop) == 2 * (shirt.neck[1] - shirt.neck[0]) + 2 * shirt.front_scoop  # the front edge dips


def test_enclosure_check_tells_inside_from_outside():
    h, shirt = Hanger(), SHIRTS["medium"]
    mesh = shirt_mesh(shirt, h)
    c = np.array(h.centre)
    for side in (-1, 1):  # as generated, the shirt is draped over both arms
        assert arm_enclosure(mesh.points, mesh.triangles, c, h.tip(side)).enclosed
    behind = mesh.points + [0.0, 0.05, 0.0]  # the same shirt 5 cm behind the hanger: not on it
    assert not arm_enclosure(behind, mesh.triangles, c, h.tip(-1)).enclosed
    lowered = mesh.points - [0.0, 0.0, 0.03]  # hanging below the arm, as a shirt that slid off
    assert not arm_enclosure(lowered, mesh.triangles, c, h.tip(-1)).enclosed
    collar = mesh.points[mesh.neckline(shirt)]
    assert safety_margin(collar, h.tip(-1)) < 0  # the flat collar ends inside the tip


def test_start_state_is_half_inserted(vtbt_harness):
    """Seeded episodes start with the right arm inside the shirt and the left one outside, the
    clamped right shoulder where the other hand holds it."""
    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.robot.interfaces import SceneTruth

    b = MujocoBackend(robot=str(STATION / "setup.yaml"))
    mesh = shirt_mesh(SHIRTS["medium"], Hanger())
    starts = []
    for seed in (0, 1):
        b.start(seed)
        t = b.robot.part("truth", SceneTruth).read()
        V = t.vertices["shirt"]
        assert arm_enclosure(V, t.labels["faces"], t.points["hanger"], t.points["right_tip"]).enclosed
        assert not arm_enclosure(V, t.labels["faces"], t.points["hanger"], t.points["left_tip"]).enclosed
        clamped = clamped_vertices(SHIRTS["medium"], mesh)
        assert np.abs(V[clamped] - mesh.points[clamped]).max() < 0.02  # held where the hand holds it (+-1.5 cm along the arm)
        assert safety_margin(V[t.labels["neckline"]], t.points["left_tip"]) < -0.1  # collar far inside the tip
        starts.append(V)
    assert np.abs(starts[0] - starts[1]).max() > 0.002  # seeds differ


def test_verify_hanging_fails_on_the_start_state(vtbt_harness):
    res = vtbt_harness.run_skill("verify_hanging", robot=str(STATION / "setup.yaml"), max_time_s=1.0)
    assert res.status == "FAILURE" and "left 0%" in res.reason, res.reason
    assert res.outputs["right_enclosed"] is True and res.outputs["left_enclosed"] is False


def test_a_pinch_on_the_shirt_is_felt_and_held_and_open_fingers_hold_nothing(vtbt_harness):
    """Both pads feel the pinched shirt (normal force on the gel, not cancelled by the crumpled
    triangles' scattered contact normals), the lock holds it, and it lets go when the fingers open."""
    from vtbt.backends.mujoco.backend import MujocoBackend
    from vtbt.robot.interfaces import Gripper, TactileSensor

    b = MujocoBackend(robot=str(STATION / "setup.yaml"))
    tool = [0.0, 90.0, 0.0]
    edge = [0.74, -0.03, 0.46]  # 2-6 cm inside the left edge of the hanging half
    approach = {"tree": "pinch", "root": {"sequence": [
        {"skill": "open_gripper"},
        {"skill": "move_to_pose", "inputs": {"position": [0.46, -0.03, 0.46], "rpy_deg": tool}},
        {"skill": "move_to_pose", "params": {"linear": True, "speed_m_s": 0.05}, "inputs": {"position": edge, "rpy_deg": tool}},
    ]}}
    assert vtbt_harness.run_tree(approach, backend=b, max_time_s=30).status == "SUCCESS"
    lock = next(c for c in b.observers if type(c).__name__ == "MujocoClothLock")  # the run's own
    assert lock.vertex < 0  # the open fingers straddle the shirt and touch it: no pinch
    b.run_until(b.robot.part("gripper", Gripper).close_to(0.0008, force_n=10.0))
    b.advance(0.3)
    frames = [b.robot.part(p, TactileSensor).read() for p in ("left_pad", "right_pad")]
    assert all(f.contact and f.normal_force_n > 1.0 for f in frames), [f.normal_force_n for f in frames]
    assert lock.vertex >= 0
    for _ in range(20):  # the lock judges the step's solved contact forces, not scratch memory
        b.step()
        assert np.isfinite(lock.force) and lock.force == pytest.approx(lock.pinch()[0])

    # lift the pinch 4 cm: the shirt, held below on the hanger, pulls the finger down; the gel's
    # shear says so, and the held patch stays at the pads (a soft lock let it stretch away)
    from skills.common.poses import pose
    from vtbt.robot.interfaces import Arm

    pad = b.robot.part("left_pad", TactileSensor)
    held = [int(b.model.eq_obj2id[e]) for e in lock.eqs if b.data.eq_active[e]]
    def patch() -> np.ndarray:
        return np.array([b.data.xpos[v] - b.data.geom_xpos[lock.pads[0]] for v in held])
    before = patch()
    b.run_until(b.robot.part("arm", Arm).move_linear(pose([0.74, -0.03, 0.50], tool), speed_m_s=0.05))
    b.advance(0.3)
    f = pad.read()
    R = b.data.cam_xmat[pad.cam].reshape(3, 3)
    shear_world = f.shear_force_n[0] * R[:, 0] - f.shear_force_n[1] * R[:, 1]  # image v = -camera y
    assert shear_world[2] < -0.1 and lock.vertex >= 0, (shear_world, lock.vertex)
    assert np.linalg.norm(patch() - before, axis=1).max() < 0.003
    b.run_until(b.robot.part("gripper", Gripper).open())
    assert lock.vertex < 0


@pytest.mark.parametrize("dz", [-0.02, 0.02])
def test_the_tree_reaches_its_search_line_without_touching_the_hanger(vtbt_harness, dz):
    """The bench moves the search line +-2 cm (Fig. 8): the hanging tree's joint motion to its ready
    pose must clear the free tip at either end (measured: 3 cm up, the pads hit it)."""
    from skills.force_tracking_enclose.collect import search_line_moved, task_tree
    from vtbt.backends.mujoco.backend import MujocoBackend

    doc = task_tree()
    first = doc["root"]["sequence"]
    upto = next(i for i, n in enumerate(first) if n.get("name") == "to_ready")
    doc["root"] = {"sequence": first[:upto + 1]}
    doc["blackboard"] = search_line_moved(doc["blackboard"], lambda z: z + dz)
    b = MujocoBackend(robot=str(STATION / "setup.yaml"))
    res = vtbt_harness.run_tree(doc, backend=b, max_time_s=20)
    assert res.status == "SUCCESS", res.reason
    tcp = b.data.xpos[b.model.body("kinova_gen3_2f140/gripper_base").id]
    assert tcp[2] == pytest.approx(doc["blackboard"]["ready"][2], abs=0.005)
