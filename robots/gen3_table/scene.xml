<!-- A table with a block on it and an overhead RGB-D camera; the arm mounts at arm_mount. -->
<mujoco model="gen3_table">
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <visual><global offwidth="1280" offheight="960"/><quality shadowsize="0"/></visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.8 0.76" rgb2="0.74 0.72 0.68" width="256" height="256"/>
    <material name="table" texture="grid" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0.5 0 2.5" dir="0 0 -1" directional="true"/>
    <geom name="table" type="plane" size="1.5 1.5 0.05" material="table" friction="0.8 0.01 0.001"/>
    <site name="arm_mount" pos="0 0 0"/>
    <body name="block" pos="0.5 -0.15 0.02">
      <freejoint name="block"/>
      <geom name="block" type="box" size="0.02 0.02 0.02" mass="0.1" rgba="0.8 0.2 0.15 1" friction="1.0 0.01 0.001"
            condim="4"/>
    </body>
    <site name="place_target" pos="0.45 0.2 0.0005" size="0.03 0.03 0.0005" type="box" rgba="0.2 0.6 0.2 0.6"/>
    <!-- RealSense D435 colour stream at 640 x 480: fx = fy = 615 px (42.66 deg vertical), 1.2 m above the table -->
    <camera name="overhead" pos="0.45 0 1.2" xyaxes="0 -1 0 1 0 0" fovy="42.66"/>
  </worldbody>
</mujoco>
