name: cloth_pinch
scene: scene.xml
robots:
  - {robot: ../../../robots/kinova_gen3_2f85, mount: arm_mount}
parts:
  front: {type: camera, camera: front, width: 640, height: 480}
