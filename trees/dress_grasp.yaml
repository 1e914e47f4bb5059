tree: dress_grasp
description: >
  Issue 6 / the dressing paper's Fig. 5a-b: segment the hanging gown (Mask R-CNN, shipped weights),
  grasp its collar near the hanging point with one hand and the edge next to it with the other
  (each confirmed by tactile contact), take the clips off the rail, lift the gown and check by touch
  that both grippers still hold it.
robot: dressing_gown
tick_hz: 50
root:
  name: dress_grasp
  sequence:
    - skill: wait
      name: settle
      params: {duration_s: 2.0}
    - skill: mask_rcnn_grasp
      name: grasp_collar_then_edge
      outputs: {left_grasp_pose: "{left_pose}", right_grasp_pose: "{right_pose}", collar_point: "{collar_point}",
                edge_point: "{edge_point}", first_arm: "{first_arm}"}
    - skill: release_latch
      name: off_the_rail
      params: {latch: rail}
    - parallel:
        - skill: move_to_pose
          name: lift_left
          params: {arm: left_arm, linear: true, speed_m_s: 0.08}
          inputs: {pose: "{left_pose}", offset: [-0.06, 0, 0.15]}
        - skill: move_to_pose
          name: lift_right
          params: {arm: right_arm, linear: true, speed_m_s: 0.08}
          inputs: {pose: "{right_pose}", offset: [-0.06, 0, 0.15]}
      name: lift
      success: all
    - skill: cloth_held
      name: held_by_both
      params: {hold_s: 1.5, timeout_s: 2.0, min_force_n: 0.5, locks: [left_cloth_lock, right_cloth_lock]}
