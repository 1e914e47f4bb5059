name: panda_erd
description: >
  Franka Panda loaded from the example-robot-data package's URDF (not a file of ours): how a user
  adds a robot from their own URDF without touching code.
urdf: package://example-robot-data/robots/panda_description/urdf/panda.urdf
parts:
  arm:
    type: arm
    joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
    tool: panda_hand_tcp
    limits:
      velocity: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]   # rad/s, the URDF
      acceleration: [5, 5, 5, 5, 5, 5, 5]
      jerk: [50, 50, 50, 50, 50, 50, 50]
      effort: [87, 87, 87, 87, 12, 12, 12]                        # N m, the URDF
    gains:
      kp: [600, 600, 600, 600, 150, 150, 50]
      kd: [40, 40, 40, 40, 8, 8, 3]
    home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  gripper:
    type: gripper
    joints: [panda_finger_joint1, panda_finger_joint2]
    max_width_m: 0.08
    force_n: 30
    max_force_n: 70     # Franka Hand: 70 N continuous
    speed_m_s: 0.05
    max_speed_m_s: 0.1
