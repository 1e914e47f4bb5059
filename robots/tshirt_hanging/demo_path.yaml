# The demonstration path for the medium shirt: the polyline a person guides the gripper along (the
# T-shirt paper teaches it in admittance mode), relative to the grasp point, in the walk's plane
# (parallel to the hanger's, at the tree's plane_y; dx, dz in m; the free hanger tip is to the left, -x).
# From a grasp on the left edge at the search line (about 20 cm right of the free tip) the collar
# is drawn left and up to the tip's height, then on level past the tip, so that the neckline
# passes it at the arm's height, not above (the shirt stretches: on tight drapes the pinch lets go
# 2 cm further, at 16 N), lifted well above it (the shoulder must clear the arm) and carried back
# over it, so that it falls onto the arm when let go.
# Resampled every step_m. `vtbt collect tshirt-demo` walks it on the trained shirt and records the
# shear at each waypoint.
step_m: 0.01
waypoints_m:
  - [0.0, 0.0]
  - [-0.12, 0.08]
  - [-0.22, 0.17]
  - [-0.28, 0.19]
  - [-0.28, 0.30]
  - [-0.15, 0.30]
