"""The dressing scene (robots/dressing_gown): seeded episodes, rail hooks, and the Mask R-CNN grasp
skill's perception replayed from a recording (issue 6)."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from vtbt.backends.mujoco.backend import MujocoBackend
from vtbt.backends.replay import ReplayBackend
from vtbt.bt.loader import load_tree
from vtbt.robot.config import ConfigError, load_setup
from vtbt.runtime.runner import run

CLIP_Z, RAIL_X = 1.15, 0.42  # robots/dressing_gown/episode.py


def _top_row(b):
    return b.robot.parts["truth"].read().vertices["gown"][26::27]


def test_episodes_are_seeded_and_the_rail_holds_the_gown():
    b = MujocoBackend(robot="dressing_gown")
    b.start(3)
    info3 = dict(b.episode_info)
    rail = b.robot.parts["rail"]
    assert sum(rail.state().engaged) == 2  # two clips on the collar
    b.start(4)
    assert b.episode_info != info3
    b.start(3)
    assert b.episode_info == info3  # same seed, same episode
    b.advance(0.4)
    hooked = _top_row(b)[info3["hook_columns"]]
    assert np.abs(hooked[:, 2] - CLIP_Z).max() < 0.02  # hanging from the clips
    assert not b.robot.parts["left_cloth_lock"].state().locked  # nothing pinches: no lock
    rail.release()
    assert not any(rail.state().engaged)
    b.advance(0.3)
    assert _top_row(b)[:, 2].max() < CLIP_Z - 0.2  # off the rail, nothing holds it: it falls
    b.close()


def test_setup_names_a_missing_episode_file(tmp_path):
    (tmp_path / "setup.yaml").write_text("name: x\nepisode: nowhere.py\nrobots: []\n")
    with pytest.raises(ConfigError, match="episode file not found"):
        load_setup(str(tmp_path / "setup.yaml"))


PERCEIVE = {"tree": "perceive_gown", "tick_hz": 20, "root": {"sequence": [
    {"skill": "wait", "params": {"duration_s": 1.5}},
    {"skill": "mask_rcnn_grasp", "params": {"execute": False},
     "outputs": {"collar_point": "{collar_point}", "edge_point": "{edge_point}", "first_arm": "{first_arm}",
                 "first_grasp_pose": "{first_pose}"}},
]}}


def test_skill_on_a_recorded_episode_through_the_replay_backend(tmp_path):
    """Record a live episode, replay it without a simulator: the skill plans the same grasps from
    the recorded camera, and they are where a collar and an edge hang."""
    path = tmp_path / "perceive.yaml"
    path.write_text(yaml.safe_dump(PERCEIVE))
    live = run(load_tree(str(path)), MujocoBackend(robot="dressing_gown"), log_dir=str(tmp_path / "rec"), record=True,
               seed=11)
    assert live.status == "SUCCESS", (live.failed_node, live.reason)
    replay = run(load_tree(str(path)), ReplayBackend(recording=str(tmp_path / "rec")), log_dir=str(tmp_path / "rep"),
                 seed=11)
    assert replay.status == "SUCCESS", (replay.failed_node, replay.reason)
    for key in ("/collar_point", "/edge_point"):
        np.testing.assert_allclose(replay.blackboard[key], live.blackboard[key], atol=1e-6)
    c, e = np.array(live.blackboard["/collar_point"]), np.array(live.blackboard["/edge_point"])
    assert abs(c[0] - RAIL_X) < 0.05 and CLIP_Z - 0.07 < c[2] < CLIP_Z + 0.01  # on the collar, at the clips
    assert abs(e[0] - RAIL_X) < 0.06 and 0.05 < c[2] - e[2] < 0.15 and abs(e[1] - c[1]) < 0.2  # edge below, beside
    assert replay.blackboard["/first_arm"] == live.blackboard["/first_arm"]


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_dress_grasp_lifts_the_gown(seed):
    tree = load_tree("trees/dress_grasp.yaml")
    res = run(tree, MujocoBackend(robot="dressing_gown"), seed=seed, max_time_s=60)
    assert res.status == "SUCCESS", (res.failed_node, res.reason)
