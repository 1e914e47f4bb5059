name: dressing_gown
description: >
  Issue 6's dressing scene: a back-opening gown hung by its collar from a rail, two Gen3 arms with
  tactile grippers (prefixes left_, right_), a front RGB-D camera at 320 x 240, a seated mannequin
  (prefix user_). episode.py randomises gown colour, lighting, hang, fold-over and the user's arm.
scene: scene.xml
episode: episode.py
control_hz: 500
robots:
  - {robot: ../kinova_gen3_2f85, mount: left_mount, prefix: left_}
  - {robot: ../kinova_gen3_2f85, mount: right_mount, prefix: right_}
  - {robot: mannequin, mount: seat, prefix: user_}   # a prop: no parts (mannequin/robot.yaml)
parts:
  front: {type: camera, camera: front, width: 320, height: 240, rate_hz: 15}
  rail: {type: latch, equalities: [hook_0, hook_1, hook_2, hook_3, hook_4, hook_5, hook_6, hook_7, hook_8, hook_9, hook_10, hook_11, hook_12, hook_13, hook_14, hook_15, hook_16, hook_17, hook_18, hook_19]}
  left_cloth_lock: {type: cloth_lock, flex: gown, pads: [left_left_pad, left_right_pad], body: left_left_finger,
                    equality: left_grasp_lock, min_force_n: 1.0, release_gap_m: 0.01}
  right_cloth_lock: {type: cloth_lock, flex: gown, pads: [right_left_pad, right_right_pad], body: right_left_finger,
                     equality: right_grasp_lock, min_force_n: 1.0, release_gap_m: 0.01}
  episode: {type: episode}
  truth:
    type: truth
    flexes: [gown]
    bodies: {left_tcp: left_gripper_base, right_tcp: right_gripper_base, user_shoulder: user_right_upperarm,
             user_elbow: user_right_lowerarm, user_hand: user_right_hand}
