# expect: 5:66: param 'below_px' needs above_px >= 0
tree: dead_band_without_above
root:
  skill: force_tracking_enclose
  params: {demo: d.npz, field: f.pt, method: tracking, below_px: 1.0}
  inputs: {x_grasp: [0.7, 0.0, 0.4]}
