# The demonstration path for the medium shirt: the polyline a person guides the gripper along (the
# T-shirt paper teaches it in admittance mode), relative to the grasp point, in the walk's plane
# (parallel to the hanger's, at the tree's plane_y; dx, dz in m; the free hanger tip is to the left, -x).
# From a grasp on the side seam at the search line (0.41 m, where the camera sees the seam stand still
# over +-2 cm; x about 0.695, 16 cm right of the free tip and 24 cm below it) the collar is drawn left
# and up to the tip's height, on past the tip (the collar's end lags the pinch 12-14 cm from there),
# lifted well above it (the shoulder must clear the arm) and carried back 24 cm over the arm, so that it
# falls onto the arm when let go (let go 8 cm sooner, of the bench's grasps 4 hung instead of 5).
# Resampled every step_m. `vtbt collect tshirt-demo` walks it on the trained shirt and records the
# shear at each waypoint.
step_m: 0.01
waypoints_m:
  - [0.0, 0.0]
  - [-0.11, 0.14]
  - [-0.21, 0.23]
  - [-0.30, 0.25]
  - [-0.30, 0.36]
  - [-0.06, 0.36]
