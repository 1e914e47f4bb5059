<!-- Four finger links with touch sites; two balls rest on links 1 and 3 only. -->
<mujoco model="touch_hand">
  <option timestep="0.002"/>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1" directional="true"/>
    <body name="link0" pos="0.0 0 0.1"><geom type="box" size="0.02 0.01 0.005"/><site name="s0" type="box" size="0.021 0.011 0.007"/></body>
    <body name="link1" pos="0.1 0 0.1"><geom type="box" size="0.02 0.01 0.005"/><site name="s1" type="box" size="0.021 0.011 0.007"/></body>
    <body name="link2" pos="0.2 0 0.1"><geom type="box" size="0.02 0.01 0.005"/><site name="s2" type="box" size="0.021 0.011 0.007"/></body>
    <body name="link3" pos="0.3 0 0.1"><geom type="box" size="0.02 0.01 0.005"/><site name="s3" type="box" size="0.021 0.011 0.007"/></body>
    <body name="ball_a" pos="0.1 0 0.115"><freejoint/><geom type="sphere" size="0.01" mass="0.01"/></body>
    <body name="ball_b" pos="0.3 0 0.115"><freejoint/><geom type="sphere" size="0.01" mass="0.002"/></body>
  </worldbody>
  <sensor>
    <touch name="touch0" site="s0"/>
    <touch name="touch1" site="s1"/>
    <touch name="touch2" site="s2"/>
    <touch name="touch3" site="s3"/>
  </sensor>
</mujoco>
