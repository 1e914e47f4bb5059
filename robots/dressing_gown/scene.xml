<!-- Dressing scene: a back-opening hospital gown hung by its collar on a rail (clips on short
     cords), two Gen3 arms with tactile grippers on a frame, an RGB-D camera over the robot's
     shoulder looking at the gown, and a seated mannequin (example-robot-data human.urdf, mounted by
     setup.yaml at `seat`). episode.py randomises colour, light, hang, fold-over and arm pose.

     Gown: flexcomp grid 20 x 27 at 35 mm (0.665 m wide along world y, 0.91 m tall), vertex id =
     ix * 27 + iy; the quaternion maps grid x -> world y, grid y -> world z, so iy = 26 is the top
     (collar) row. Rail hooks: connect equalities between top-row vertex bodies and world points
     (eq_data[3:6]), switched with eq_active. Grasp locks: one connect equality per gripper whose
     body2 and anchors the cloth_lock part sets when the pads pinch the cloth. -->
<mujoco model="dressing_gown">
  <option timestep="0.002" integrator="discrete" solver="CG" tolerance="1e-6" cone="elliptic" impratio="10"/>
  <visual><global offwidth="1280" offheight="960"/><quality shadowsize="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4"/></visual>
  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.55 0.55 0.52" rgb2="0.6 0.6 0.57" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="6 6"/>
  </asset>
  <worldbody>
    <light name="key" pos="0.3 0.6 2.6" dir="0.1 -0.3 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <light name="fill" pos="1.5 -1.0 2.0" dir="-0.5 0.4 -0.6" diffuse="0.3 0.3 0.3"/>
    <geom name="floor" type="plane" size="3 3 0.05" material="floor"/>
    <geom name="frame" type="box" pos="-0.1 0 0.4" size="0.08 0.5 0.4" rgba="0.3 0.3 0.35 1"/>
    <site name="left_mount" pos="0 0.35 0.8"/>
    <site name="right_mount" pos="0 -0.35 0.8"/>
    <!-- rail on two posts; clips hang the collar 50 cm below it on cords (visual only; room for an arm above the collar) -->
    <geom name="rail" type="capsule" fromto="0.42 -0.75 1.65 0.42 0.75 1.65" size="0.008" rgba="0.7 0.7 0.72 1"/>
    <geom name="post_l" type="cylinder" fromto="0.42 0.75 0 0.42 0.75 1.65" size="0.015" rgba="0.5 0.5 0.52 1"/>
    <geom name="post_r" type="cylinder" fromto="0.42 -0.75 0 0.42 -0.75 1.65" size="0.015" rgba="0.5 0.5 0.52 1"/>
    <body name="clip_0" mocap="true" pos="0.42 0.2 1.15">
      <geom name="cord_0" type="capsule" fromto="0 0 0 0 0 0.5" size="0.002" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0"/>
      <geom name="clip_0" type="box" size="0.006 0.01 0.008" rgba="0.15 0.15 0.15 1" contype="0" conaffinity="0"/>
    </body>
    <body name="clip_1" mocap="true" pos="0.42 0.05 1.15">
      <geom name="cord_1" type="capsule" fromto="0 0 0 0 0 0.5" size="0.002" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0"/>
      <geom name="clip_1" type="box" size="0.006 0.01 0.008" rgba="0.15 0.15 0.15 1" contype="0" conaffinity="0"/>
    </body>
    <!-- seat of the user beside the gown, facing the robot -->
    <geom name="chair_seat" type="box" pos="1.2 -0.55 0.45" size="0.22 0.22 0.03" rgba="0.35 0.25 0.2 1"/>
    <geom name="chair_back" type="box" pos="1.42 -0.55 0.75" size="0.02 0.22 0.3" rgba="0.35 0.25 0.2 1"/>
    <site name="seat" pos="1.2 -0.55 0.6" xyaxes="-1 0 0 0 0 1"/>
    <flexcomp name="gown" type="grid" dim="2" count="20 27 1" spacing=".035 .035 .035" pos="0.42 0 0.73"
              quat="0.5 0.5 0.5 0.5" radius="0.004" rgba="0.35 0.55 0.75 1" mass="0.3">
      <elasticity young="5e4" poisson="0.2" thickness="1e-3" elastic2d="both" damping="2e-3"/>
      <contact condim="4" solref="0.004 1" selfcollide="none" friction="1.0 0.01 0.001"/>
      <edge equality="false"/>
    </flexcomp>
    <!-- RealSense D435 (fovy 42.66 deg) over the robot's shoulder, looking at the hanging gown -->
    <camera name="front" pos="-0.05 0 1.9" xyaxes="0 -1 0 0.905 0 0.425" fovy="42.66"/>
  </worldbody>
  <equality>
    <!-- the 20 top-row vertices (ix * 27 + 26) can each be hooked; episode.py activates two -->
    <connect name="hook_0" body1="gown_26" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_1" body1="gown_53" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_2" body1="gown_80" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_3" body1="gown_107" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_4" body1="gown_134" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_5" body1="gown_161" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_6" body1="gown_188" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_7" body1="gown_215" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_8" body1="gown_242" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_9" body1="gown_269" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_10" body1="gown_296" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_11" body1="gown_323" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_12" body1="gown_350" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_13" body1="gown_377" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_14" body1="gown_404" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_15" body1="gown_431" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_16" body1="gown_458" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_17" body1="gown_485" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_18" body1="gown_512" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="hook_19" body1="gown_539" body2="world" anchor="0 0 0" active="false" solref="0.004 1"/>
    <connect name="left_grasp_lock" body1="left_left_finger" body2="gown_0" anchor="0 0 0" active="false"/>
    <connect name="right_grasp_lock" body1="right_left_finger" body2="gown_0" anchor="0 0 0" active="false"/>
  </equality>
</mujoco>
