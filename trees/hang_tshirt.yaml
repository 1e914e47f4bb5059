tree: hang_tshirt
description: >
  The T-shirt paper's pipeline (Sec. III): the hanger's right half is inside the shirt and its
  other end is free; the shirt's left half hangs below it. Find the shirt's edge on a search line
  by touch (Algorithm 1, retried once from a wider range; where the front camera sees the edge hang
  4 cm or more in front of or behind the line, the range is taken about it, at its depth) and keep the confirming probe, 1.5 cm
  inside the edge, closed as the grasp (one pad feels no shirt: regrasp 1 cm further in; search once
  more if that fails too), walk the enclosing trajectory tracking the demonstration's shear
  (Algorithm 2; the force limit stops it and releases the shirt safely; the shirt slipping out of
  the pinch stops it too, and the scene decides whether it hangs) to its end, the collar carried back over the free arm.
  Release (opening the fingers
  only 3 cm, so they do not sweep the collar off the arm), draw the fingers out, report what the
  camera sees, and check from the scene that the shirt hangs on both hanger arms.
robot: tshirt_hanging
tick_hz: 50
blackboard:
  ready: [0.46, -0.03, 0.46]        # left of the hanging shirt, fingers pointing at it (world, m)
                                    # (5 cm above the search line on purpose: the way to a ready pose at 0.41 leaves
                                    # another drape, whose edge drifts 2.4 cm over the bench's +-2 cm: docs/hanging.md)
  search_left: [0.58, -0.03, 0.41]  # Algorithm 1's x_left: surely no shirt between the fingers
  search_right: [0.74, -0.03, 0.41] # x_right: surely shirt
  wide_left: [0.55, -0.03, 0.41]    # the retry's wider range
  wide_right: [0.78, -0.03, 0.41]   # (nominal: an edge the camera sees hang 4 cm or more off this depth moves all four there)
  tool: [0.0, 90.0, 0.0]            # fingers pointing +x along the search line, closing across the hanger plane
  hanger_centre: [0.70, 0.0, 0.70]  # the hanger as the other hand holds it (known: Sec. III-B)
  free_tip: [0.53, 0.0, 0.65]       # its free (left) arm's tip
  hook_top: [0.70, 0.0, 0.78]       # the top of its hook, straight up from the centre
  pinch_slipped: false              # set by the watch beside a walk: the shirt slipped out of the pinch
root:
  name: hang_tshirt
  sequence:
    - skill: open_gripper
      name: open
    - skill: move_to_pose
      name: to_ready
      inputs: {position: "{ready}", rpy_deg: "{tool}"}
    - skill: look_at                   # the free arm bare, out of the arm's way: the reference for arm_covered
      name: see_the_bare_arm
      params: {camera: front}
      outputs: {frame: "{bare_view}"}
    - name: search_where_the_edge_hangs  # an edge hanging 4 cm or more off the line's depth: the camera gives Algorithm 1's
                                         # range there (Sec. III-C); nearer, the fingers close round it (the medium's seam, 1.5-3 cm)
      fallback:
        - name: ranges_from_view
          sequence:
            - skill: search_line_from_view
              name: range_from_view
              params: {box_lo: &box_lo [0.52, -0.14, 0.25], box_hi: &box_hi [1.0, 0.10, 0.62], keep_within_m: 0.04}   # below the hanger, right of the fingers
              inputs: {frame: "{bare_view}", line: "{search_left}"}
              outputs: {x_left: "{search_left}", x_right: "{search_right}", edge: "{seen_edge}"}
            - skill: search_line_from_view
              name: wider_range_from_view
              params: {box_lo: *box_lo, box_hi: *box_hi, keep_within_m: 0.04, left_m: 0.05, right_m: 0.09}
              inputs: {frame: "{bare_view}", line: "{wide_left}"}
              outputs: {x_left: "{wide_left}", x_right: "{wide_right}"}
        - skill: log
          name: keep_the_nominal_line
          params: {message: "the camera does not see the shirt's edge at the search height: searching the nominal line"}
    - name: find_and_grasp
      retry:
        name: search_and_grasp
        sequence:
          - name: find_edge
            fallback:
              - name: search
                timeout:
                  skill: tactile_binary_search_grasp
                  params: {close_width_m: 0.0008, force_n: 20.0, retreat: true, verify_right: false, hold: true, grasp_offset_m: 0.015}
                  # 20 N, well inside the 2F-140's range: the pinch then holds 2 x 0.8 x 20 = 32 N of pull before the shirt
                  # slips out (at 10 N seed 0's walks slipped out or missed on every plane tried; at 20 N three of four hang it)
                  inputs: {x_left: "{search_left}", x_right: "{search_right}", rpy_deg: "{tool}"}
                  outputs: {x_grasp: "{x_grasp}", probes: "{probes}"}
                seconds: 90
              - name: search_again_wider
                timeout:
                  skill: tactile_binary_search_grasp
                  params: {close_width_m: 0.0008, force_n: 20.0, retreat: true, verify_right: false, hold: true, grasp_offset_m: 0.015}
                  inputs: {x_left: "{wide_left}", x_right: "{wide_right}", rpy_deg: "{tool}"}
                  outputs: {x_grasp: "{x_grasp}", probes: "{probes}"}
                seconds: 90
          - name: felt_or_reopen
            fallback:
              - skill: cloth_held
                name: grasp_felt
                params: {pads: [left_pad, right_pad], locks: [cloth_lock], hold_s: 0.3, timeout_s: 2.0}
              - name: grasp_deeper             # one pad feels no shirt: the pinch caught the very edge;
                sequence:                      # regrasp 1 cm further in, from here (going back drags it)
                  - skill: open_gripper
                    name: open_at_the_edge
                  - skill: move_to_pose
                    name: one_cm_further_in
                    params: {linear: true, speed_m_s: 0.02}
                    inputs: {position: "{x_grasp}", rpy_deg: "{tool}", offset: [0.01, 0.0, 0.0]}
                    outputs: {reached_position: "{x_grasp}"}
                  - skill: close_gripper
                    name: close_further_in
                    params: {force_n: 20.0, expect_object: false}
                  - skill: cloth_held
                    name: deeper_grasp_felt
                    params: {pads: [left_pad, right_pad], locks: [cloth_lock], hold_s: 0.3, timeout_s: 2.0}
              - name: reopen
                sequence:
                  - skill: open_gripper
                    name: let_go_empty
                  - force_failure:
                      skill: log
                      params: {message: "the grasp holds no shirt (the edge moved after the search): searching again"}
                    name: report_empty_grasp
      attempts: 2
    - name: enclose_or_let_go
      fallback:
        - name: enclose
          timeout:
            name: walk_and_measure       # walked to its end: no camera watch at the top of the lift any more (with a 20 N pinch
            parallel:                    # seed 0's collar passes behind the tip there and the carry back over the arm hangs it;
                                         # lowered and walked again instead, it missed; at 10 N no walk again hung a bench run)
              - skill: force_tracking_enclose
                name: walk
                params:
                  method: tracking
                  demo: skills/force_tracking_enclose/data/demo_medium.npz
                  field: skills/force_tracking_enclose/data/field_medium.pt
                  rpy_deg: [0.0, 90.0, 0.0]
                  plane_y: 0.015             # 1.5 cm behind the hanger plane: the collar's back layer must pass behind the free tip
                                             # (measured on seeds 0-3: the fixed path hangs 2 here; the tracker 1, here as at y = 0)
                  waypoint_tolerance_m: 0.02 # a held shirt drags the arm 1-2 cm off a waypoint (the default 3 mm aborts such walks)
                  palm_m: [0.05, 0.15]       # the 2F-140's palm behind the fingers, kept off the free arm: where the path relative
                  palm_clearance_m: 0.045    # to the grasp brings it within 4.5 cm (3.5 cm thick either side, the wire 0.7), the
                                             # walk goes under the arm (the medium's held-back and faulted bench walks pressed on it)
                  fingers_m: [0.05, 0.01]    # the 2F-140's fingers behind and ahead of the tool point, kept 1 cm off the hook's
                  hook_clearance_m: 0.01     # axis (its wire 0.5 cm in radius, +0.5): the carry back from a grasp 5 cm right of the
                                             # demonstration's ends at the hook (the medium's runs 5 and 9: a finger 32 N on it)
                  force_limit_px: 14.0       # protects the gel; it does not catch a slip of the pinch (2 x 0.8 x 20 N = 32 N):
                                             # measured at a 10 N grip, the mean read 3-7 px at 13-16 N (markers saturate where the shirt covers little of the gel)
                  shear_limit_n: 25.0        # ... so the pad's own estimate is limited too: the pinch holds 32 N, the medium's hung bench
                                             # walks peak at 8.6-14.3 N; stiff large's run 5 read 0.7 px at 20.4 N, then 22.3 px in one frame
                  # Algorithm 2 as the station needs it (the paper's defaults in vtbt skills force_tracking_enclose):
                  min_force_px: 1.5        # the grasp alone reads 0.2-0.6 px: only a rising shear is evidence for Eq. 3
                  fit_informative_only: true
                  prior_points: 2          # Eq. 3 leans towards the uncorrected field while readings are few
                  forget: 0.7              # ... and follows a shirt that pulls harder on part of the path only
                  horizon: 10              # Eq. 4 over the next 10 cm of path
                  max_step_m: 0.02
                  max_shift_m: 0.03        # D's walks are shifted +-3 cm: beyond, the field extrapolates
                  above_px: 3.0            # move the path only to pull less than the demonstration, and only where the
                                           # field predicts 3 px over it: far over its validation RMSE (0.23 px), so its own error does not move it
                  rebase: true             # compare shear relative to the grasp's: a pinch that already reads 4.6 px
                                           # (seed 2; the demonstration's read 0.3) made the tracker pull less all the way
                  proper_fit_only: true    # a fit of Eq. 3 that mirrors N_o (det A <= 0) moves nothing: the medium's bench runs 0
                                           # and 9 fitted A_zz -5.2 and -1.4 where the pull turned down, and were lowered 3 cm
                  downhill_only: true      # the shift steps (2 cm a waypoint) only where the step itself is predicted to track
                                           # better: stiff large's runs 0-2 swung from +3 to -3 cm in x over three waypoints, to the limit
                  timeout_s: 300.0
                inputs: {x_grasp: "{x_grasp}", hanger_centre: "{hanger_centre}", free_tip: "{free_tip}", hook_top: "{hook_top}"}
                outputs: {peak_force_px: "{peak_force_px}", trajectory: "{trajectory}", forces: "{forces}", x_end: "{x_end}",
                          stopped_by: "{stopped_by}", peak_shear_n: "{peak_shear_n}", forces_n: "{forces_n}"}
              - skill: collar_margin
                name: margin
                outputs: {margin_m: "{margin_m}", free_arm_inside: "{free_arm_inside}", collar_at_top: "{collar_at_top}"}
              - skill: cloth_held        # a shirt that slips out of the pinch stops the walk there (it would walk on empty)
                name: still_pinched
                params: {pads: [], locks: [cloth_lock], hold_s: 0.0, timeout_s: 1.0, watch: true}
                outputs: {slipped: "{pinch_slipped}"}
            success: one
          seconds: 330
        - name: slipped_out              # the shirt slipped out of the pinch on a walk: nothing is left to walk with,
          sequence:                      # so release and let the scene say whether it hangs (measured with a wider
            - condition: "{pinch_slipped}"   # tracker: a stiff large shirt that slipped out on a walk hung)
              name: the_shirt_slipped_out
            - skill: log
              name: report_slip
              params: {message: "the shirt slipped out of the pinch: the walk stopped there"}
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
      params: {width_m: 0.03}          # just wide enough to free the pinch: opened fully (14 cm) the fingers swept the
                                       # collar off the free arm's outer end (measured on seed 6: 100 % -> 33 % inside)
    - skill: move_to_pose
      name: draw_fingers_out
      params: {linear: true, speed_m_s: 0.05}
      inputs: {position: "{x_end}", rpy_deg: "{tool}", offset: [-0.08, 0.0, 0.0]}
    - skill: wait
      name: let_it_settle
      params: {duration_s: 2.0}
    - name: camera_verdict             # what a real robot sees (reported; the scene's truth below decides)
      force_success:
        skill: arm_covered
        name: free_arm_covered
        inputs: {root: "{hanger_centre}", tip: "{free_tip}", reference: "{bare_view}"}
        outputs: {covered: "{free_arm_covered}"}
    - skill: verify_hanging
      name: hangs_on_both_arms
