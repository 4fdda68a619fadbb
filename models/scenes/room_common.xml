<!-- What every obstacle room shares: the airframe flown (airframe.xml, which the env maps to
     that airframe's MJCF: models/airframes/README.md), a 10 x 10 x 3 m room (read by the planner from
     the numerics room_min / room_max), a floor, light and cameras. Textures are small builtins
     (a few kB), unlike clover4/scene.xml's 5 MB skybox, because a scene is loaded per process
     and copied per env when the env randomises mass. Included by each room; not a model alone. -->
<mujoco model="airpilot room">
  <include file="airframe.xml"/>

  <!-- Capacity for contacts and the solver's scratch stack, sized to the drone: MuJoCo's
       defaults (njmax 500, nconmax 100, nstack about 1.28M numbers) make every mjData 13 MB,
       which a fresh process pays in page faults (about 8 ms per env). Tumbling crashes into the
       floor and the rooms' obstacles use at most 7 contacts, 28 constraint rows and 346 stack
       numbers (measured); a scene that adds bodies may need more (MuJoCo then warns, and the env
       ends the episode as diverged). -->
  <size njmax="100" nconmax="25" nstack="50000"/>

  <statistic center="5 5 1.2" extent="11"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="-135" elevation="-35" offwidth="1280" offheight="720"/>
    <quality shadowsize="2048"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="32" height="192"/>
    <texture type="2d" name="room_floor" builtin="checker" mark="edge" rgb1="0.25 0.27 0.3" rgb2="0.18 0.2 0.22" markrgb="0.7 0.7 0.7" width="64" height="64"/>
    <material name="room_floor" texture="room_floor" texuniform="true" texrepeat="1 1" reflectance="0.1"/>
    <material name="obstacle" rgba="0.75 0.55 0.35 1"/>
    <material name="obstacle_dark" rgba="0.45 0.35 0.3 1"/>
    <material name="foliage" rgba="0.25 0.5 0.25 1"/>
    <material name="room_edge" rgba="0.9 0.9 0.9 0.25"/>
  </asset>

  <custom>
    <numeric name="room_min" data="0 0 0"/>   <!-- m, ENU: the room the planner plans in -->
    <numeric name="room_max" data="10 10 3"/>
  </custom>

  <worldbody>
    <light name="sun" pos="5 5 8" dir="0.3 0.3 -1" directional="true" castshadow="true"/>
    <geom name="floor" type="plane" pos="5 5 0" size="6 6 0.05" material="room_floor"/>
    <!-- The room's outline, for the eye only: no collisions, not an obstacle. -->
    <geom name="room_edge_x0" type="box" pos="5 0 0.005" size="5 0.01 0.005" material="room_edge" contype="0" conaffinity="0"/>
    <geom name="room_edge_x1" type="box" pos="5 10 0.005" size="5 0.01 0.005" material="room_edge" contype="0" conaffinity="0"/>
    <geom name="room_edge_y0" type="box" pos="0 5 0.005" size="0.01 5 0.005" material="room_edge" contype="0" conaffinity="0"/>
    <geom name="room_edge_y1" type="box" pos="10 5 0.005" size="0.01 5 0.005" material="room_edge" contype="0" conaffinity="0"/>
    <camera name="overview" pos="-3 -3 6" xyaxes="1 -1 0 0.5 0.5 0.7"/>
    <camera name="top" pos="5 5 14" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <!-- Marks of the standard start (0.5, 0.5, 1.0) and goal (9.5, 9.5, 1.5). -->
    <site name="mission_start" pos="0.5 0.5 1.0" size="0.05" rgba="0.2 0.8 0.2 0.6"/>
    <site name="mission_goal" pos="9.5 9.5 1.5" size="0.05" rgba="0.9 0.2 0.2 0.6"/>
  </worldbody>
</mujoco>
