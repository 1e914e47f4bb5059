# expect: 8:49: param 'box_hi' with box_lo: box: every lower bound must be under its upper one, got lo (0.52, -0.14, 0.62) hi (1.0, 0.1, 0.25)
tree: params_wrong_together
blackboard:
  line: [0.58, -0.03, 0.41]
root:
  skill: search_line_from_view
  name: range_from_view
  params: {box_lo: [0.52, -0.14, 0.62], box_hi: [1.0, 0.10, 0.25]}
  inputs: {frame: "{line}", line: "{line}"}
