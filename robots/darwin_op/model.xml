<!--
  ROBOTIS DARwIn-OP (kid size, 20 DOF), primitive geometry.
  Dimensions from the paper's authors' OP kinematics (hipOffsetX 0.008, hipOffsetY 0.037,
  hipOffsetZ 0.096, thigh = tibia = 0.093, footHeight 0.0335 m) and ROBOTIS' published
  masses (2.9 kg in all; MX-28 servos, 2.5 N·m stall torque at 12 V). See README.md.
  Conventions: x forward, y left, z up; every joint angle is 0 in the straight pose shown here;
  joint axes are +x (roll), +y (pitch), +z (yaw).
-->
<mujoco model="darwin_op">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <default>
    <joint damping="0.3" armature="0.01" frictionloss="0.02"/>
    <position kp="12" forcerange="-2.5 2.5" inheritrange="1"/>
    <geom contype="1" conaffinity="1" friction="1.0 0.005 0.0001" rgba="0.75 0.75 0.78 1"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" rgba="0.25 0.27 0.32 1"/>
    </default>
    <default class="sole">
      <geom rgba="0.15 0.15 0.15 1" friction="1.0 0.005 0.0001"/>
    </default>
  </default>

  <worldbody>
    <body name="torso" pos="0 0 0.30">
      <freejoint name="root"/>
      <inertial pos="-0.0223 0 -0.0124" mass="0.9756" diaginertia="0.00254 0.00219 0.00198"/>
      <geom name="torso" type="box" size="0.05 0.06 0.065"/>
      <site name="torso" pos="0 0 0" size="0.008" rgba="1 0.5 0 1"/>
      <site name="imu" pos="-0.01 0 0.0" size="0.006" rgba="0 1 0 1"/>

      <body name="neck" pos="-0.003 0 0.0497">
        <joint name="head_pan" axis="0 0 1" range="-90 90"/>
        <inertial pos="0 0 0.01" mass="0.0244" diaginertia="1e-5 1e-5 1e-5"/>
        <body name="head" pos="0 0 0.0272">
          <joint name="head_tilt" axis="0 1 0" range="-40 40"/>
          <inertial pos="-0.0127 0 0.0135" mass="0.158" diaginertia="1.3e-4 1.3e-4 1.3e-4"/>
          <geom class="visual" type="sphere" pos="0 0 0.03" size="0.045"/>
        </body>
      </body>

      <body name="l_shoulder" pos="-0.003 0.06035 0.0262">
        <joint name="l_sho_pitch" axis="0 1 0" range="-180 180"/>
        <inertial pos="0 0.0013 -0.0135" mass="0.0259" diaginertia="5e-6 5e-6 5e-6"/>
        <body name="l_upper_arm" pos="0 0.02165 -0.016">
          <joint name="l_sho_roll" axis="1 0 0" range="-45 135"/>
          <inertial pos="0 0 -0.0362" mass="0.1684" diaginertia="6e-5 6e-5 2e-5"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.06" size="0.018"/>
          <body name="l_lower_arm" pos="0.016 0 -0.06">
            <joint name="l_el" axis="0 1 0" range="-160 0"/>
            <inertial pos="0 0 -0.05" mass="0.0593" diaginertia="8e-5 8e-5 1e-5"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.129" size="0.014"/>
          </body>
        </body>
      </body>
      <body name="r_shoulder" pos="-0.003 -0.06035 0.0262">
        <joint name="r_sho_pitch" axis="0 1 0" range="-180 180"/>
        <inertial pos="0 -0.0013 -0.0135" mass="0.0259" diaginertia="5e-6 5e-6 5e-6"/>
        <body name="r_upper_arm" pos="0 -0.02165 -0.016">
          <joint name="r_sho_roll" axis="1 0 0" range="-135 45"/>
          <inertial pos="0 0 -0.0362" mass="0.1684" diaginertia="6e-5 6e-5 2e-5"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.06" size="0.018"/>
          <body name="r_lower_arm" pos="0.016 0 -0.06">
            <joint name="r_el" axis="0 1 0" range="-160 0"/>
            <inertial pos="0 0 -0.05" mass="0.0593" diaginertia="8e-5 8e-5 1e-5"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.129" size="0.014"/>
          </body>
        </body>
      </body>

      <body name="l_hip_yaw_link" pos="-0.008 0.037 -0.096">
        <joint name="l_hip_yaw" axis="0 0 1" range="-60 60"/>
        <inertial pos="0 0 0.0102" mass="0.027" diaginertia="1e-5 1e-5 1e-5"/>
        <body name="l_hip_roll_link">
          <joint name="l_hip_roll" axis="1 0 0" range="-30 60"/>
          <inertial pos="-0.0139 0 -0.0182" mass="0.167" diaginertia="5e-5 5e-5 5e-5"/>
          <body name="l_thigh">
            <joint name="l_hip_pitch" axis="0 1 0" range="-100 35"/>
            <inertial pos="0 0 -0.063" mass="0.119" diaginertia="1.1e-4 1.1e-4 3e-5"/>
            <geom name="l_thigh" type="capsule" fromto="0 0 -0.015 0 0 -0.078" size="0.02"/>
            <body name="l_shank" pos="0 0 -0.093">
              <joint name="l_knee" axis="0 1 0" range="0 130"/>
              <inertial pos="-0.0065 0 -0.054" mass="0.0703" diaginertia="7e-5 7e-5 2e-5"/>
              <geom name="l_shank" type="capsule" fromto="0 0 -0.015 0 0 -0.078" size="0.018"/>
              <body name="l_ankle_link" pos="0 0 -0.093">
                <joint name="l_ankle_pitch" axis="0 1 0" range="-70 70"/>
                <inertial pos="-0.0185 0 0" mass="0.1671" diaginertia="5e-5 5e-5 5e-5"/>
                <body name="l_foot">
                  <joint name="l_ankle_roll" axis="1 0 0" range="-45 45"/>
                  <inertial pos="-0.0005 0.0095 -0.026" mass="0.0794" diaginertia="3e-5 6e-5 8e-5"/>
                  <geom name="l_foot" class="sole" type="box" pos="-0.0005 0.0095 -0.0295" size="0.052 0.033 0.004"/>
                  <site name="left_sole" pos="0 0 -0.0335" size="0.006" rgba="0 0 1 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <body name="r_hip_yaw_link" pos="-0.008 -0.037 -0.096">
        <joint name="r_hip_yaw" axis="0 0 1" range="-60 60"/>
        <inertial pos="0 0 0.0102" mass="0.027" diaginertia="1e-5 1e-5 1e-5"/>
        <body name="r_hip_roll_link">
          <joint name="r_hip_roll" axis="1 0 0" range="-60 30"/>
          <inertial pos="-0.0139 0 -0.0182" mass="0.167" diaginertia="5e-5 5e-5 5e-5"/>
          <body name="r_thigh">
            <joint name="r_hip_pitch" axis="0 1 0" range="-100 35"/>
            <inertial pos="0 0 -0.063" mass="0.119" diaginertia="1.1e-4 1.1e-4 3e-5"/>
            <geom name="r_thigh" type="capsule" fromto="0 0 -0.015 0 0 -0.078" size="0.02"/>
            <body name="r_shank" pos="0 0 -0.093">
              <joint name="r_knee" axis="0 1 0" range="0 130"/>
              <inertial pos="-0.0065 0 -0.054" mass="0.0703" diaginertia="7e-5 7e-5 2e-5"/>
              <geom name="r_shank" type="capsule" fromto="0 0 -0.015 0 0 -0.078" size="0.018"/>
              <body name="r_ankle_link" pos="0 0 -0.093">
                <joint name="r_ankle_pitch" axis="0 1 0" range="-70 70"/>
                <inertial pos="-0.0185 0 0" mass="0.1671" diaginertia="5e-5 5e-5 5e-5"/>
                <body name="r_foot">
                  <joint name="r_ankle_roll" axis="1 0 0" range="-45 45"/>
                  <inertial pos="-0.0005 -0.0095 -0.026" mass="0.0794" diaginertia="3e-5 6e-5 8e-5"/>
                  <geom name="r_foot" class="sole" type="box" pos="-0.0005 -0.0095 -0.0295" size="0.052 0.033 0.004"/>
                  <site name="right_sole" pos="0 0 -0.0335" size="0.006" rgba="0 0 1 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="torso" body2="l_thigh"/>
    <exclude body1="torso" body2="r_thigh"/>
  </contact>

  <actuator>
    <position name="l_hip_yaw" joint="l_hip_yaw"/>
    <position name="l_hip_roll" joint="l_hip_roll"/>
    <position name="l_hip_pitch" joint="l_hip_pitch"/>
    <position name="l_knee" joint="l_knee"/>
    <position name="l_ankle_pitch" joint="l_ankle_pitch"/>
    <position name="l_ankle_roll" joint="l_ankle_roll"/>
    <position name="r_hip_yaw" joint="r_hip_yaw"/>
    <position name="r_hip_roll" joint="r_hip_roll"/>
    <position name="r_hip_pitch" joint="r_hip_pitch"/>
    <position name="r_knee" joint="r_knee"/>
    <position name="r_ankle_pitch" joint="r_ankle_pitch"/>
    <position name="r_ankle_roll" joint="r_ankle_roll"/>
    <position name="l_sho_pitch" joint="l_sho_pitch"/>
    <position name="l_sho_roll" joint="l_sho_roll"/>
    <position name="l_el" joint="l_el"/>
    <position name="r_sho_pitch" joint="r_sho_pitch"/>
    <position name="r_sho_roll" joint="r_sho_roll"/>
    <position name="r_el" joint="r_el"/>
    <position name="head_pan" joint="head_pan"/>
    <position name="head_tilt" joint="head_tilt"/>
  </actuator>

  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
  </sensor>
</mujoco>
