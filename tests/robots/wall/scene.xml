<!-- A rigid wall in front of the Gen3's home tool pose (tool z along +x at x = 0.606 m). -->
<mujoco model="wall">
  <option timestep="0.002" integrator="implicitfast"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05"/>
    <site name="arm_mount" pos="0 0 0"/>
    <geom name="wall" type="box" pos="0.70 0 0.45" size="0.02 0.3 0.3" solref="0.002 1" solimp="0.99 0.999 0.001"
          rgba="0.5 0.5 0.6 1"/>
  </worldbody>
</mujoco>
