<!--
  Kinova Gen3 (7-DoF, spherical wrist) with a Robotiq-2F-140-like parallel gripper (the T-shirt
  paper's gripper) carrying two GelSight-Mini-sized tactile pads. The same arm as ../kinova_gen3_2f85;
  only the stroke (140 mm) and the palm differ. Robot only (no world): Pinocchio and MuJoCo both load this file.

  Kinematics: joint origins of Kinova's published Gen3 7-DoF description (kortex_description,
  gen3.urdf; the same offsets as the DH table of the Gen3 user guide: d1 = 0.1564 + 0.1284,
  d3 = 0.2104 + 0.2104, d5 = 0.2084 + 0.1059, d7 = 0.1059 + 0.0615 m). Link masses, centres of mass
  and inertias from the same description; geometry is primitive (capsules, boxes).
  Joint limits from the user guide: 2, 4, 6 are limited to +-128.9, +-147.8, +-120.3 deg (Kinova's
  URDF), the others are continuous on the robot and limited to +-2 pi here.
  Gripper: 140 mm stroke (2 x 70 mm), pads 18.6 x 14.3 mm of gel (GelSight Mini sensing area), each
  with an orthographic camera behind it for the simulated tactile image; each finger's geoms are in
  their own geom group (4 left, 5 right) so its tactile render can hide them.
-->
<mujoco model="kinova_gen3_2f140">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="gen3">
      <joint axis="0 0 1" damping="0.5" frictionloss="0.0"/>
      <geom type="capsule" contype="0" conaffinity="0" group="1" rgba="0.75 0.75 0.78 1"/>
      <default class="big"><joint armature="0.25" range="-6.2832 6.2832"/></default>
      <default class="small"><joint armature="0.08" range="-6.2832 6.2832"/></default>
    </default>
    <default class="gripper">
      <geom contype="1" conaffinity="1" condim="4" friction="1.0 0.01 0.001" solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.15 0.15 0.15 1"/>
      <joint type="slide" axis="0 1 0" range="0 0.07" damping="2" armature="0.01" solreflimit="0.002 1"/>
      <!-- GelSight-Mini-sized gel: softer contact, so the gel takes the indentation -->
      <default class="gel"><geom type="box" solref="0.01 1" solimp="0.9 0.99 0.002" rgba="0.85 0.65 0.2 1"/></default>
    </default>
  </default>
  <worldbody>
    <body name="base_link" childclass="gen3">
      <inertial pos="-0.000648 -0.000166 0.084487" mass="1.697" diaginertia="0.004622 0.004495 0.002079"/>
      <geom fromto="0 0 0 0 0 0.14" size="0.05"/>
      <body name="shoulder_link" pos="0 0 0.15643" euler="3.14159265358979 0 0">
        <inertial pos="-2.3e-05 -0.010364 -0.07336" mass="1.3773" diaginertia="0.00457 0.004831 0.001409"/>
        <joint name="joint_1" class="big"/>
        <geom fromto="0 0 0 0 0 -0.12" size="0.045"/>
        <body name="half_arm_1_link" pos="0 0.005375 -0.12838" euler="1.5707963267949 0 0">
          <inertial pos="-4.4e-05 -0.09958 -0.013278" mass="1.1636" diaginertia="0.011088 0.001072 0.011255"/>
          <joint name="joint_2" class="big" range="-2.41 2.41"/>
          <geom fromto="0 0 0 0 -0.2 0" size="0.045"/>
          <body name="half_arm_2_link" pos="0 -0.21038 -0.006375" euler="-1.5707963267949 0 0">
            <inertial pos="-4.4e-05 -0.006641 -0.117892" mass="1.1636" diaginertia="0.010932 0.011127 0.001043"/>
            <joint name="joint_3" class="big"/>
            <geom fromto="0 0 0 0 0 -0.2" size="0.045"/>
            <body name="forearm_link" pos="0 0.006375 -0.21038" euler="1.5707963267949 0 0">
              <inertial pos="-1.8e-05 -0.075478 -0.015006" mass="0.9302" diaginertia="0.008147 0.000631 0.008316"/>
              <joint name="joint_4" class="big" range="-2.66 2.66"/>
              <geom fromto="0 0 0 0 -0.2 0" size="0.04"/>
              <body name="spherical_wrist_1_link" pos="0 -0.20843 -0.006375" euler="-1.5707963267949 0 0">
                <inertial pos="1e-06 -0.009432 -0.063883" mass="0.6781" diaginertia="0.001596 0.001607 0.000399"/>
                <joint name="joint_5" class="small"/>
                <geom fromto="0 0 0 0 0 -0.1" size="0.035"/>
                <body name="spherical_wrist_2_link" pos="0 0.00017505 -0.10593" euler="1.5707963267949 0 0">
                  <inertial pos="1e-06 -0.045483 -0.00965" mass="0.6781" diaginertia="0.001641 0.00041 0.001641"/>
                  <joint name="joint_6" class="small" range="-2.23 2.23"/>
                  <geom fromto="0 0 0 0 -0.1 0" size="0.035"/>
                  <body name="bracelet_link" pos="0 -0.10593 -0.00017505" euler="-1.5707963267949 0 0">
                    <inertial pos="-0.000281 -0.011402 -0.029798" mass="0.5006" diaginertia="0.000587 0.000369 0.000609"/>
                    <joint name="joint_7" class="small"/>
                    <geom fromto="0 0 0 0 0 -0.055" size="0.035"/>
                    <site name="flange" pos="0 0 -0.061525" euler="3.14159265358979 0 0"/>
                    <!-- gripper: tool z axis points out of the flange, fingers open along +-y -->
                    <body name="gripper_base" pos="0 0 -0.061525" euler="3.14159265358979 0 0" childclass="gripper">
                      <inertial pos="0 0 0.05" mass="0.925" diaginertia="0.0012 0.0012 0.0006"/>
                      <geom name="gripper_palm" type="box" pos="0 0 0.05" size="0.035 0.075 0.05" rgba="0.2 0.2 0.22 1"/>
                      <site name="tcp" pos="0 0 0.1493"/>
                      <body name="left_finger" pos="0 0 0.1">
                        <inertial pos="0 0.012 0.05" mass="0.05" diaginertia="2e-5 2e-5 1e-5"/>
                        <joint name="left_finger_joint"/>
                        <geom name="left_finger_link" type="box" pos="0 0.0125 0.03" size="0.0125 0.0075 0.03" group="4"/>
                        <geom name="left_pad" class="gel" pos="0 0.0025 0.0493" size="0.00715 0.0025 0.0093" group="4"/>
                        <site name="left_pad_center" pos="0 0 0.0493" euler="1.5707963267949 0 0"/>
                        <!-- the gel's camera: 6 mm behind the gel surface, image 320 px along the finger, 240 across -->
                        <camera name="left_pad_cam" pos="0 0.006 0.0493" xyaxes="0 0 1 1 0 0" projection="orthographic" fovy="0.0143"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.1">
                        <inertial pos="0 -0.012 0.05" mass="0.05" diaginertia="2e-5 2e-5 1e-5"/>
                        <joint name="right_finger_joint" axis="0 -1 0"/>
                        <geom name="right_finger_link" type="box" pos="0 -0.0125 0.03" size="0.0125 0.0075 0.03" group="5"/>
                        <geom name="right_pad" class="gel" pos="0 -0.0025 0.0493" size="0.00715 0.0025 0.0093" group="5"/>
                        <site name="right_pad_center" pos="0 0 0.0493" euler="-1.5707963267949 0 0"/>
                        <camera name="right_pad_cam" pos="0 -0.006 0.0493" xyaxes="0 0 1 -1 0 0" projection="orthographic" fovy="0.0143"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="joint_1" joint="joint_1" ctrlrange="-39 39"/>
    <motor name="joint_2" joint="joint_2" ctrlrange="-39 39"/>
    <motor name="joint_3" joint="joint_3" ctrlrange="-39 39"/>
    <motor name="joint_4" joint="joint_4" ctrlrange="-39 39"/>
    <motor name="joint_5" joint="joint_5" ctrlrange="-9 9"/>
    <motor name="joint_6" joint="joint_6" ctrlrange="-9 9"/>
    <motor name="joint_7" joint="joint_7" ctrlrange="-9 9"/>
    <motor name="left_finger" joint="left_finger_joint" ctrlrange="-120 120"/>
    <motor name="right_finger" joint="right_finger_joint" ctrlrange="-120 120"/>
  </actuator>
</mujoco>
