<!-- A cloth patch hanging from a rail, and a rigid peg, for the tactile pads to press. -->
<mujoco model="cloth_pinch">
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10" solver="CG" tolerance="1e-6"/>
  <worldbody>
    <light pos="0.5 0 2.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05"/>
    <site name="arm_mount" pos="0 0 0"/>
    <!-- looks at the cloth from -y (cloth plane x-z at y = 0) -->
    <camera name="front" pos="0.70 -0.45 0.42" xyaxes="1 0 0 0 0 1" fovy="42.66"/>
    <geom name="occluder" type="box" pos="0.74 -0.2 0.40" size="0.01 0.01 0.01" contype="0" conaffinity="0" rgba="0.2 0.2 0.8 1"/>
    <flexcomp name="cloth" type="grid" dim="2" count="13 9 1" spacing="0.01 0.01 0.01" pos="0.70 0 0.42"
              euler="90 0 0" radius="0.0008" mass="0.02">
      <contact condim="4" friction="0.8" selfcollide="none" solref="0.004 1"/>
      <edge equality="true"/>
      <pin id="8 17 26 35 44 53 62 71 80 89 98 107 116"/>
    </flexcomp>
  </worldbody>
</mujoco>
