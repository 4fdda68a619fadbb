<!-- Scene for the Holybro X500 v2 (PX4 gz): floor, lights, cameras. The drone itself is in x500.xml. -->
<mujoco model="x500 scene">
  <include file="x500.xml"/>

  <!-- Capacity for contacts and the solver's scratch stack, sized to the drone: MuJoCo's defaults
       (njmax 500, nconmax 100, nstack about 1.28M numbers) make every mjData 13 MB, which a fresh
       process pays in page faults (about 8 ms per env). Tumbling crashes of the Clover into the floor
       and the rooms' obstacles use at most 7 contacts, 28 constraint rows and 346 stack numbers
       (measured); this drone's five collision boxes, dropped tumbling on the floor 20 times, used at
       most 16 contacts, 64 rows and 598 numbers (measured). A scene that adds bodies may need more
       (MuJoCo then warns, and the env ends the episode as diverged). -->
  <size njmax="100" nconmax="25" nstack="50000"/>

  <statistic center="2.5 2.5 1" extent="8"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="-130" elevation="-25" offwidth="1920" offheight="1080"/>
    <quality shadowsize="4096"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="128" height="768"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.25 0.27 0.3" rgb2="0.18 0.2 0.22" markrgb="0.7 0.7 0.7" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="1 1" reflectance="0.15"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 8" dir="0.3 0.3 -1" directional="true" castshadow="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane"/>
    <camera name="overview" pos="-4 -4 5" xyaxes="1 -1 0 0.45 0.45 0.77"/>
    <camera name="side" pos="2.5 -6 2" xyaxes="1 0 0 0 0.3 1"/>
  </worldbody>
</mujoco>
