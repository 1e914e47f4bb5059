tree: hang_tshirt
description: >
  The T-shirt paper's pipeline (Sec. III): the hanger's right half is inside the shirt and its
  other end is free. Find the shirt's left edge on a search line by touch (Algorithm 1, retried
  once from a wider range), grasp it, walk the enclosing trajectory tracking the demonstration's
  shear (Algorithm 2; the gel's force limit stops it and releases the shirt safely), release,
  step back and check from the scene that the shirt hangs on both hanger arms.
robot: tshirt_hanging
tick_hz: 50
blackboard:
  search_left: [0.62, 0.0, 0.49]    # Algorithm 1's x_left: surely no shirt between the fingers (world, m)
  search_right: [0.80, 0.0, 0.49]   # x_right: surely shirt
  wide_left: [0.56, 0.0, 0.49]      # the retry's wider range
  wide_right: [0.86, 0.0, 0.49]
  up: [0.0, 0.0, 0.0]               # tool pointing up: the fingers straddle the hanging shirt
root:
  name: hang_tshirt
  sequence:
    - skill: open_gripper
      name: open
    - name: find_edge
      fallback:
        - name: search
          timeout:
            skill: tactile_binary_search_grasp
            params: {close_width_m: 0.0008, force_n: 10.0}
            inputs: {x_left: "{search_left}", x_right: "{search_right}", rpy_deg: "{up}"}
            outputs: {x_grasp: "{x_grasp}", probes: "{probes}"}
          seconds: 90
        - name: search_again_wider
          timeout:
            skill: tactile_binary_search_grasp
            params: {close_width_m: 0.0008, force_n: 10.0}
            inputs: {x_left: "{wide_left}", x_right: "{wide_right}", rpy_deg: "{up}"}
            outputs: {x_grasp: "{x_grasp}", probes: "{probes}"}
          seconds: 90
    - skill: move_to_pose
      name: to_grasp
      params: {linear: true, speed_m_s: 0.05}
      inputs: {position: "{x_grasp}", rpy_deg: "{up}"}
    - skill: close_gripper
      name: grasp
      params: {force_n: 10.0, expect_object: false}
    - skill: cloth_held
      name: grasp_felt
      params: {pads: [left_pad, right_pad], locks: [cloth_lock], hold_s: 0.3, timeout_s: 2.0}
    - name: enclose_or_let_go
      fallback:
        - name: enclose
          timeout:
            skill: force_tracking_enclose
            params:
              method: tracking
              demo: skills/force_tracking_enclose/data/demo_medium.npz
              field: skills/force_tracking_enclose/data/field_medium.pt
              force_limit_px: 10.0
            inputs: {x_grasp: "{x_grasp}"}
            outputs: {peak_force_px: "{peak_force_px}", trajectory: "{trajectory}", forces: "{forces}"}
          seconds: 120
        - name: safe_abort
          sequence:
            - skill: open_gripper
              name: let_go
            - force_failure:
                skill: log
                params: {message: "enclosing stopped: the shirt was released"}
              name: report_abort
    - skill: open_gripper
      name: release
    - skill: wait
      name: let_it_settle
      params: {duration_s: 3.0}
    - skill: verify_hanging
      name: hangs_on_both_arms
