name: kinova_gen3_2f140
description: >
  Kinova Gen3 7-DoF (published kinematics and inertias) with a Robotiq-2F-140-like gripper (the T-shirt paper's)
  carrying two GelSight-Mini-sized tactile pads.
mjcf: gen3_2f140.xml
parts:
  arm:
    type: arm
    joints: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7]
    tool: tcp
    limits:
      velocity: [1.39, 1.39, 1.39, 1.39, 1.22, 1.22, 1.22]   # rad/s, Gen3 user guide
      acceleration: [3.0, 3.0, 3.0, 3.0, 4.0, 4.0, 4.0]      # rad/s^2, conservative
      jerk: [30, 30, 30, 30, 40, 40, 40]                     # rad/s^3
      effort: [39, 39, 39, 39, 9, 9, 9]                      # N m, Gen3 actuator peak torques
    gains:
      kp: [600, 600, 600, 600, 150, 150, 150]
      kd: [40, 40, 40, 40, 8, 8, 8]
    impedance: {translational: 600, rotational: 30, damping_ratio: 1.0, nullspace_kp: 5}
    wrench_limit_n: 60
    watchdog_s: 0.2
    home: [0.0, 0.2618, 3.1416, -2.2689, 0.0, 0.9599, 1.5708]  # Kinova's "home" (0 15 180 -130 0 55 90 deg)
  gripper:
    type: gripper
    joints: [left_finger_joint, right_finger_joint]
    actuators: [left_finger, right_finger]
    max_width_m: 0.14
    force_n: 40          # per finger; the 2F-140 grips with 10-125 N
    max_force_n: 117
    speed_m_s: 0.1       # 2F-140: 30-250 mm/s
    max_speed_m_s: 0.15
  left_pad:               # GelSight-Mini-like: 240 x 320 image, 7 x 9 markers (docs/tactile.md)
    # 1 px per N up to 30 px a marker: a shirt pinched with 10 N covers a third to a half of the
    # gel, so the mean displacement follows the pull up to ~13 N (at 3 px/N, 14 px it flattened above 1 N)
    type: tactile
    camera: left_pad_cam
    pad_geom: left_pad
    hide_group: 4
    rate_hz: 30
    gel: {stiffness_n_per_m3: 1.0e8, max_indent_m: 0.0015, marker_gain_px_per_n: 1.0, marker_max_px: 30.0, noise_std: 1.5}
  right_pad:
    type: tactile
    camera: right_pad_cam
    pad_geom: right_pad
    hide_group: 5
    rate_hz: 30
    gel: {stiffness_n_per_m3: 1.0e8, max_indent_m: 0.0015, marker_gain_px_per_n: 1.0, marker_max_px: 30.0, noise_std: 1.5, seed: 1}
