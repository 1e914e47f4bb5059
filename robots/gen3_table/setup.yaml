name: gen3_table
description: One Kinova Gen3 with a 2F-85-like gripper on a table, a block to move, an overhead camera.
scene: scene.xml
control_hz: 500
robots:
  - {robot: ../kinova_gen3_2f85, mount: arm_mount}
parts:
  overhead: {type: camera, camera: overhead, width: 640, height: 480}
