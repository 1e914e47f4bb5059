# The demonstration path for the medium shirt: the polyline a person guides the gripper along (the
# T-shirt paper teaches it in admittance mode), relative to the grasp point, in the walk's plane
# (parallel to the hanger's, at the tree's plane_y; dx, dz in m; the free hanger tip is to the left, -x).
# From a grasp on the left edge at the search line (about 20 cm right of the free tip) the collar
# is drawn left and up to the tip's side (the shirt stretches: ~13 N at the pinch on the medium
# shirt), lifted well above it (the shoulder must clear the arm) and carried back over it, so
# that it falls onto the arm when let go.
# Resampled every step_m. `vtbt collect tshirt-demo` walks it on the trained shirt and records the
# shear at each waypoint.
step_m: 0.01
waypoints_m:
  - [0.0, 0.0]
  - [-0.12, 0.06]
  - [-0.24, 0.14]
  - [-0.27, 0.20]
  - [-0.27, 0.30]
  - [-0.12, 0.30]
