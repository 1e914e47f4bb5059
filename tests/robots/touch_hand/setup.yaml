name: touch_hand
scene: scene.xml
robots: []
parts:
  touch: {type: touch, sensors: [touch0, touch1, touch2, touch3], threshold_n: 0.01}
