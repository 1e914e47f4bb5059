# The demonstration path for the medium shirt: the polyline a person would guide the gripper along
# (the T-shirt paper teaches it in admittance mode), relative to the grasp point, in the hanger
# plane (dx, dz in m; the free hanger tip is to the left, -x). Resampled every step_m.
# `vtbt collect tshirt-demo` walks it on the trained shirt and records the shear at each waypoint.
step_m: 0.01
waypoints_m:
  - [0.0, 0.0]
  - [-0.08, 0.02]
  - [-0.16, 0.05]
  - [-0.24, 0.09]
  - [-0.28, 0.15]
  - [-0.28, 0.23]
  - [-0.22, 0.28]
