<!-- COEX Clover 4 quadrotor. Every physical number and its source: README.md beside this file.
     Frames: world ENU, body FLU (x forward, y left, z up). Rotor order is PX4's quad X order:
     1 front-right (CCW), 2 rear-left (CCW), 3 front-left (CW), 4 rear-right (CW). -->
<mujoco model="clover4">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" density="0" viscosity="0"/>

  <default>
    <default class="clover4">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom type="box" group="3" density="0" friction="0.8 0.005 0.0001"/>
      </default>
      <!-- Thrust along the rotor axis (site z); ctrl is the rotor thrust in newtons.
           The yaw reaction torque is moment_constant * thrust, opposite to the spin. -->
      <default class="rotor">
        <motor ctrlrange="0 10.3436"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="frame_black" rgba="0.08 0.08 0.09 1"/>
    <material name="arm_grey" rgba="0.35 0.35 0.38 1"/>
    <material name="prop_ccw" rgba="0.15 0.45 0.95 0.6"/>
    <material name="prop_cw" rgba="0.95 0.35 0.15 0.6"/>
    <material name="deck_white" rgba="0.9 0.9 0.92 1"/>
  </asset>

  <worldbody>
    <body name="clover4" pos="0 0 1" childclass="clover4">
      <freejoint name="root"/>
      <!-- 1.5 kg with the inertia of a 0.355 x 0.355 x 0.125 m box: the mass of the Clover
           simulation that the paper flew (see README.md for the 0.7 kg CAD set). -->
      <inertial pos="0 0 0" mass="1.5" diaginertia="0.017706 0.017706 0.031506"/>
      <geom name="body_collision" class="collision" size="0.1775 0.1775 0.0625"/>
      <geom name="deck" type="box" size="0.06 0.06 0.02" material="deck_white" class="visual"/>
      <geom name="battery" type="box" pos="0 0 -0.035" size="0.07 0.025 0.015" material="frame_black" class="visual"/>
      <geom name="arm_1" type="capsule" fromto="0 0 0 0.083 -0.083 0.015" size="0.008" material="arm_grey" class="visual"/>
      <geom name="arm_2" type="capsule" fromto="0 0 0 -0.083 0.083 0.015" size="0.008" material="arm_grey" class="visual"/>
      <geom name="arm_3" type="capsule" fromto="0 0 0 0.083 0.083 0.015" size="0.008" material="arm_grey" class="visual"/>
      <geom name="arm_4" type="capsule" fromto="0 0 0 -0.083 -0.083 0.015" size="0.008" material="arm_grey" class="visual"/>
      <geom name="prop_1" type="cylinder" pos="0.083 -0.083 0.026" size="0.06 0.003" material="prop_ccw" class="visual"/>
      <geom name="prop_2" type="cylinder" pos="-0.083 0.083 0.026" size="0.06 0.003" material="prop_ccw" class="visual"/>
      <geom name="prop_3" type="cylinder" pos="0.083 0.083 0.026" size="0.06 0.003" material="prop_cw" class="visual"/>
      <geom name="prop_4" type="cylinder" pos="-0.083 -0.083 0.026" size="0.06 0.003" material="prop_cw" class="visual"/>
      <geom name="leg_1" type="capsule" fromto="0.05 -0.05 -0.02 0.07 -0.07 -0.0625" size="0.004" material="frame_black" class="visual"/>
      <geom name="leg_2" type="capsule" fromto="-0.05 0.05 -0.02 -0.07 0.07 -0.0625" size="0.004" material="frame_black" class="visual"/>
      <geom name="leg_3" type="capsule" fromto="0.05 0.05 -0.02 0.07 0.07 -0.0625" size="0.004" material="frame_black" class="visual"/>
      <geom name="leg_4" type="capsule" fromto="-0.05 -0.05 -0.02 -0.07 -0.07 -0.0625" size="0.004" material="frame_black" class="visual"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <site name="rotor1" pos="0.083 -0.083 0.026" size="0.01"/>
      <site name="rotor2" pos="-0.083 0.083 0.026" size="0.01"/>
      <site name="rotor3" pos="0.083 0.083 0.026" size="0.01"/>
      <site name="rotor4" pos="-0.083 -0.083 0.026" size="0.01"/>
      <camera name="onboard" pos="0 0 -0.07" xyaxes="0 -1 0 1 0 0" fovy="90"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="rotor1" class="rotor" site="rotor1" gear="0 0 1 0 0 -0.06"/>
    <motor name="rotor2" class="rotor" site="rotor2" gear="0 0 1 0 0 -0.06"/>
    <motor name="rotor3" class="rotor" site="rotor3" gear="0 0 1 0 0 0.06"/>
    <motor name="rotor4" class="rotor" site="rotor4" gear="0 0 1 0 0 0.06"/>
  </actuator>

  <sensor>
    <framepos name="position" objtype="site" objname="imu"/>
    <framequat name="attitude" objtype="site" objname="imu"/>
    <framelinvel name="linear_velocity" objtype="site" objname="imu"/>
    <gyro name="body_rates" site="imu"/>
  </sensor>

  <keyframe>
    <!-- Each rotor carries a quarter of m g = 1.5 * 9.81 N. -->
    <key name="hover" qpos="0 0 1 1 0 0 0" ctrl="3.67875 3.67875 3.67875 3.67875"/>
  </keyframe>
</mujoco>
