<!-- A tiny scene for the render tests: a red sphere "drone" on the free joint the renderer poses,
     a grey floor, a blue obstacle, one fixed camera. Flat colours without specular highlights, so
     that a pixel's hue says which object it shows. -->
<mujoco model="render test scene">
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6" specular="0 0 0"/>
    <global azimuth="90" elevation="-20"/>
  </visual>
  <default>
    <geom contype="0" conaffinity="0"/>
  </default>
  <asset>
    <material name="red" rgba="1 0 0 1" specular="0" shininess="0"/>
    <material name="blue" rgba="0 0 1 1" specular="0" shininess="0"/>
    <material name="grey" rgba="0.4 0.4 0.4 1" specular="0" shininess="0"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="10 10 0.1" material="grey"/>
    <geom name="obstacle" type="box" pos="2 1 0.4" size="0.3 0.3 0.4" material="blue"/>
    <camera name="front" pos="0 -6 1.5" xyaxes="1 0 0 0 0.1 1"/>
    <body name="drone" pos="0 0 1">
      <freejoint name="root"/>
      <geom name="hull" type="sphere" size="0.15" material="red" mass="1"/>
    </body>
  </worldbody>
</mujoco>
