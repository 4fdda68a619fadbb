<!-- Holybro X500 v2 as PX4 v1.14 simulates it in Gazebo (gz): PX4 airframe 4001_gz_x500 flying
     Tools/simulation/gz/models/x500/model.sdf. Every number and its source: README.md beside
     this file. Frames: world ENU, body FLU (x forward, y left, z up). Rotor order is PX4's quad X
     order, the SDF's rotor_0..rotor_3: 1 front-right (CCW), 2 rear-left (CCW), 3 front-left (CW),
     4 rear-right (CW). One rigid body: the SDF's base_link and its four rotor links lumped, with
     the body origin at their common centre of mass (1.87 mm above the SDF's base_link origin, so
     every SDF z below is lowered by 0.00187 m). No meshes: boxes, capsules and cylinders. -->
<mujoco model="x500">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" density="0" viscosity="0"/>

  <default>
    <default class="x500">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom type="box" group="3" density="0" friction="0.8 0.005 0.0001"/>
      </default>
      <!-- Thrust along the rotor axis (site z); ctrl is the rotor thrust in newtons, at most
           motorConstant * maxRotVelocity^2 = 8.54858e-6 * 1000^2. -->
      <default class="rotor">
        <motor ctrlrange="0 8.54858"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="frame_black" rgba="0.08 0.08 0.09 1"/>
    <material name="arm_carbon" rgba="0.2 0.2 0.22 1"/>
    <material name="motor_grey" rgba="0.55 0.55 0.58 1"/>
    <material name="prop_ccw" rgba="0.15 0.45 0.95 0.6"/>
    <material name="prop_cw" rgba="0.95 0.35 0.15 0.6"/>
    <material name="fmu_white" rgba="0.9 0.9 0.92 1"/>
  </asset>


  <worldbody>
    <body name="x500" pos="0 0 1" childclass="x500">
      <freejoint name="root"/>
      <!-- base_link 2.0 kg + 4 rotor links of 0.016077 kg; inertia of the lumped body about its
           centre of mass (README.md: the sum). -->
      <inertial pos="0 0 0" mass="2.064308" diaginertia="0.0238909 0.0238909 0.0440000"/>
      <!-- model.sdf's collision boxes: the plate and the two legs with their skids. -->
      <geom name="plate_collision" class="collision" pos="0 0 0.00513" size="0.1767767 0.1767767 0.025"/>
      <geom name="leg_right_collision" class="collision" pos="0 -0.098 -0.12487" euler="-0.35 0 0" size="0.0075 0.0075 0.105"/>
      <geom name="leg_left_collision" class="collision" pos="0 0.098 -0.12487" euler="0.35 0 0" size="0.0075 0.0075 0.105"/>
      <geom name="skid_right_collision" class="collision" pos="0 -0.132 -0.22137" size="0.125 0.0075 0.0075"/>
      <geom name="skid_left_collision" class="collision" pos="0 0.132 -0.22137" size="0.125 0.0075 0.0075"/>
      <!-- Visual stand-ins for the SDF's meshes. -->
      <geom name="plate" type="box" pos="0 0 0.02313" size="0.07 0.05 0.012" material="frame_black" class="visual"/>
      <geom name="fmu" type="box" pos="-0.025 0 0.04013" size="0.03 0.02 0.006" material="fmu_white" class="visual"/>
      <geom name="battery" type="box" pos="0 0 -0.01687" size="0.07 0.035 0.02" material="frame_black" class="visual"/>
      <geom name="arm_1" type="capsule" fromto="0 0 0.02313 0.174 -0.174 0.02313" size="0.008" material="arm_carbon" class="visual"/>
      <geom name="arm_2" type="capsule" fromto="0 0 0.02313 -0.174 0.174 0.02313" size="0.008" material="arm_carbon" class="visual"/>
      <geom name="arm_3" type="capsule" fromto="0 0 0.02313 0.174 0.174 0.02313" size="0.008" material="arm_carbon" class="visual"/>
      <geom name="arm_4" type="capsule" fromto="0 0 0.02313 -0.174 -0.174 0.02313" size="0.008" material="arm_carbon" class="visual"/>
      <geom name="motor_1" type="cylinder" pos="0.174 -0.174 0.04313" size="0.014 0.013" material="motor_grey" class="visual"/>
      <geom name="motor_2" type="cylinder" pos="-0.174 0.174 0.04313" size="0.014 0.013" material="motor_grey" class="visual"/>
      <geom name="motor_3" type="cylinder" pos="0.174 0.174 0.04313" size="0.014 0.013" material="motor_grey" class="visual"/>
      <geom name="motor_4" type="cylinder" pos="-0.174 -0.174 0.04313" size="0.014 0.013" material="motor_grey" class="visual"/>
      <!-- 13-inch props: the SDF's rotor collision box is 0.279 m long. -->
      <geom name="prop_1" type="cylinder" pos="0.174 -0.174 0.05813" size="0.1396 0.002" material="prop_ccw" class="visual"/>
      <geom name="prop_2" type="cylinder" pos="-0.174 0.174 0.05813" size="0.1396 0.002" material="prop_ccw" class="visual"/>
      <geom name="prop_3" type="cylinder" pos="0.174 0.174 0.05813" size="0.1396 0.002" material="prop_cw" class="visual"/>
      <geom name="prop_4" type="cylinder" pos="-0.174 -0.174 0.05813" size="0.1396 0.002" material="prop_cw" class="visual"/>
      <geom name="leg_right" type="capsule" fromto="0 -0.0621 -0.0262 0 -0.1339 -0.2235" size="0.0075" material="frame_black" class="visual"/>
      <geom name="leg_left" type="capsule" fromto="0 0.0621 -0.0262 0 0.1339 -0.2235" size="0.0075" material="frame_black" class="visual"/>
      <geom name="skid_right" type="capsule" fromto="-0.125 -0.132 -0.22137 0.125 -0.132 -0.22137" size="0.0075" material="frame_black" class="visual"/>
      <geom name="skid_left" type="capsule" fromto="-0.125 0.132 -0.22137 0.125 0.132 -0.22137" size="0.0075" material="frame_black" class="visual"/>
      <!-- At the centre of mass (model.sdf's imu_sensor sits 1.9 mm below it, at base_link's origin). -->
      <site name="imu" pos="0 0 0" size="0.01"/>
      <!-- rotor_0..rotor_3 link poses (the SDF's z 0.06 lowered to the centre of mass). -->
      <site name="rotor1" pos="0.174 -0.174 0.05813" size="0.01"/>
      <site name="rotor2" pos="-0.174 0.174 0.05813" size="0.01"/>
      <site name="rotor3" pos="0.174 0.174 0.05813" size="0.01"/>
      <site name="rotor4" pos="-0.174 -0.174 0.05813" size="0.01"/>
      <camera name="onboard" pos="0 0 -0.04" xyaxes="0 -1 0 1 0 0" fovy="90"/>
      <camera name="chase" pos="-1.2 0 0.5" xyaxes="0 -1 0 0.38 0 0.92" fovy="60"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="rotor1" class="rotor" site="rotor1" gear="0 0 1 0 0 -0.016"/>
    <motor name="rotor2" class="rotor" site="rotor2" gear="0 0 1 0 0 -0.016"/>
    <motor name="rotor3" class="rotor" site="rotor3" gear="0 0 1 0 0 0.016"/>
    <motor name="rotor4" class="rotor" site="rotor4" gear="0 0 1 0 0 0.016"/>
  </actuator>

  <sensor>
    <framepos name="position" objtype="site" objname="imu"/>
    <framequat name="attitude" objtype="site" objname="imu"/>
    <framelinvel name="linear_velocity" objtype="site" objname="imu"/>
    <gyro name="body_rates" site="imu"/>
  </sensor>

  <keyframe>
    <!-- Each rotor carries a quarter of m g = 2.064308 * 9.81 N. -->
    <key name="hover" qpos="0 0 1 1 0 0 0" ctrl="5.06271537 5.06271537 5.06271537 5.06271537"/>
  </keyframe>
</mujoco>
