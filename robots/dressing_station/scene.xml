<!-- Two-arm dressing station: two Gen3 arms on a shared frame, facing a seated user's side.
     The gown, rail and mannequin are added by the dressing scene (their own issue). -->
<mujoco model="dressing_station">
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <visual><global offwidth="1280" offheight="960"/><quality shadowsize="0"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.05" rgba="0.8 0.8 0.8 1"/>
    <geom name="frame" type="box" pos="-0.1 0 0.4" size="0.08 0.5 0.4" rgba="0.3 0.3 0.35 1"/>
    <site name="left_mount" pos="0 0.35 0.8"/>
    <site name="right_mount" pos="0 -0.35 0.8"/>
    <!-- RealSense D435 colour stream (fx = fy = 615 px at 640 x 480) over the workspace -->
    <camera name="overhead" pos="0.6 0 2.0" xyaxes="0 -1 0 1 0 0" fovy="42.66"/>
  </worldbody>
</mujoco>
