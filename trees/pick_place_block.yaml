tree: pick_place_block
description: >
  Pick a block from the table and place it on the green target, on a Kinova Gen3 with a
  2F-85-like gripper: approach from above, descend in a straight line, grasp and check it is
  held, carry, lower, release, retreat, go home.
robot: gen3_table
tick_hz: 50
blackboard:
  block_xyz: [0.5, -0.15, 0.02]   # block centre, world frame, m
  place_xyz: [0.45, 0.2, 0.021]
root:
  name: pick_and_place
  sequence:
    - skill: look_at
      name: snapshot
      params: {camera: overhead}
      outputs: {rgb: "{overhead_rgb}"}
    - skill: open_gripper
      name: open
    - skill: move_to_pose
      name: above_block
      inputs: {position: "{block_xyz}", offset: [0, 0, 0.12]}
    - skill: move_to_pose
      name: descend
      params: {linear: true, speed_m_s: 0.08}
      inputs: {position: "{block_xyz}"}
    - skill: close_gripper
      name: grasp
      params: {force_n: 20}
      outputs: {held: "{held}"}
    - skill: move_to_pose
      name: lift
      params: {linear: true, speed_m_s: 0.1}
      inputs: {position: "{block_xyz}", offset: [0, 0, 0.15]}
    - condition: "{held}"
      name: still_held
    - skill: move_to_pose
      name: above_target
      inputs: {position: "{place_xyz}", offset: [0, 0, 0.15]}
    - skill: move_to_pose
      name: lower
      params: {linear: true, speed_m_s: 0.08}
      inputs: {position: "{place_xyz}", offset: [0, 0, 0.002]}
    - skill: open_gripper
      name: release
    - skill: move_to_pose
      name: retreat
      params: {linear: true, speed_m_s: 0.1}
      inputs: {position: "{place_xyz}", offset: [0, 0, 0.12]}
    - skill: move_joints
      name: home
