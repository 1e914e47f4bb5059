name: dressing_station
description: Two Kinova Gen3 arms with 2F-85-like tactile grippers (parts left_arm, right_gripper, ...).
scene: scene.xml
control_hz: 500
robots:
  - {robot: ../kinova_gen3_2f85, mount: left_mount, prefix: left_}
  - {robot: ../kinova_gen3_2f85, mount: right_mount, prefix: right_}
parts:
  overhead: {type: camera, camera: overhead, width: 640, height: 480}
