<!-- 3DR Iris as PX4 v1.14 simulates it in Gazebo classic: PX4 airframe 10015_gazebo-classic_iris
     flying PX4-SITL_gazebo-classic's models/iris/iris.sdf.jinja. Every number and its source:
     README.md beside this file. Frames: world ENU, body FLU (x forward, y left, z up). Rotor order
     is PX4's quad X order, the SDF's rotor_0..rotor_3: 1 front-right (CCW), 2 rear-left (CCW),
     3 front-left (CW), 4 rear-right (CW); the front rotors sit wider (0.22 m) than the rear ones
     (0.20 m). One rigid body: base_link, /imu_link, the gps0 link and the four rotor links lumped,
     with the body origin at their common centre of mass (0.30 mm above the SDF's base_link origin,
     so every SDF z below is lowered by 0.0003 m). No meshes: boxes, capsules and cylinders. -->
<mujoco model="iris">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" density="0" viscosity="0"/>

  <default>
    <default class="iris">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom type="box" group="3" density="0" friction="0.8 0.005 0.0001"/>
      </default>
      <!-- Thrust along the rotor axis (site z); ctrl is the rotor thrust in newtons, at most
           motorConstant * maxRotVelocity^2 = 5.84e-6 * 1100^2. -->
      <default class="rotor">
        <motor ctrlrange="0 7.0664"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="shell_grey" rgba="0.25 0.25 0.27 1"/>
    <material name="arm_grey" rgba="0.35 0.35 0.38 1"/>
    <material name="prop_ccw" rgba="0.15 0.45 0.95 0.6"/>
    <material name="prop_cw" rgba="0.2 0.2 0.2 0.6"/>
    <material name="leg_black" rgba="0.08 0.08 0.09 1"/>
  </asset>


  <worldbody>
    <body name="iris" pos="0 0 1" childclass="iris">
      <freejoint name="root"/>
      <!-- base_link 1.5 kg + /imu_link 0.015 + gps0 link 0.01 + 4 rotor links of 0.005 kg; inertia of
           the lumped body about its centre of mass (README.md: the sum). -->
      <inertial pos="0 0 0" mass="1.545" diaginertia="0.0305798 0.0300338 0.0575532"/>
      <!-- iris.sdf.jinja's one collision box, base_link_inertia_collision. -->
      <geom name="body_collision" class="collision" pos="0 0 -0.0003" size="0.235 0.235 0.055"/>
      <!-- Visual stand-ins for the SDF's iris.stl. -->
      <geom name="shell" type="ellipsoid" pos="0 0 0.005" size="0.11 0.07 0.035" material="shell_grey" class="visual"/>
      <geom name="arm_1" type="capsule" fromto="0 0 0.01 0.13 -0.22 0.01" size="0.009" material="arm_grey" class="visual"/>
      <geom name="arm_2" type="capsule" fromto="0 0 0.01 -0.13 0.2 0.01" size="0.009" material="arm_grey" class="visual"/>
      <geom name="arm_3" type="capsule" fromto="0 0 0.01 0.13 0.22 0.01" size="0.009" material="arm_grey" class="visual"/>
      <geom name="arm_4" type="capsule" fromto="0 0 0.01 -0.13 -0.2 0.01" size="0.009" material="arm_grey" class="visual"/>
      <!-- The SDF's rotor collision cylinders: radius 0.128, length 0.005. -->
      <geom name="prop_1" type="cylinder" pos="0.13 -0.22 0.0227" size="0.128 0.0025" material="prop_ccw" class="visual"/>
      <geom name="prop_2" type="cylinder" pos="-0.13 0.2 0.0227" size="0.128 0.0025" material="prop_ccw" class="visual"/>
      <geom name="prop_3" type="cylinder" pos="0.13 0.22 0.0227" size="0.128 0.0025" material="prop_cw" class="visual"/>
      <geom name="prop_4" type="cylinder" pos="-0.13 -0.2 0.0227" size="0.128 0.0025" material="prop_cw" class="visual"/>
      <geom name="leg_1" type="capsule" fromto="0.06 -0.05 -0.02 0.09 -0.08 -0.054" size="0.005" material="leg_black" class="visual"/>
      <geom name="leg_2" type="capsule" fromto="-0.06 0.05 -0.02 -0.09 0.08 -0.054" size="0.005" material="leg_black" class="visual"/>
      <geom name="leg_3" type="capsule" fromto="0.06 0.05 -0.02 0.09 0.08 -0.054" size="0.005" material="leg_black" class="visual"/>
      <geom name="leg_4" type="capsule" fromto="-0.06 -0.05 -0.02 -0.09 -0.08 -0.054" size="0.005" material="leg_black" class="visual"/>
      <!-- At the centre of mass (the SDF's /imu_link sits 0.3 mm below it, at base_link's origin). -->
      <site name="imu" pos="0 0 0" size="0.01"/>
      <!-- rotor_0..rotor_3 joint poses (the SDF's z 0.023 lowered to the centre of mass). -->
      <site name="rotor1" pos="0.13 -0.22 0.0227" size="0.01"/>
      <site name="rotor2" pos="-0.13 0.2 0.0227" size="0.01"/>
      <site name="rotor3" pos="0.13 0.22 0.0227" size="0.01"/>
      <site name="rotor4" pos="-0.13 -0.2 0.0227" size="0.01"/>
      <camera name="onboard" pos="0 0 -0.04" xyaxes="0 -1 0 1 0 0" fovy="90"/>
      <camera name="chase" pos="-1.2 0 0.5" xyaxes="0 -1 0 0.38 0 0.92" fovy="60"/>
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
    <!-- Each rotor carries a quarter of m g = 1.545 * 9.81 N. -->
    <key name="hover" qpos="0 0 1 1 0 0 0" ctrl="3.7891125 3.7891125 3.7891125 3.7891125"/>
  </keyframe>
</mujoco>
