<!-- Pillars and boxes: a lab with columns, crates (two of them turned), a ball and a beam. -->
<mujoco model="airpilot pillars and boxes">
  <include file="room_common.xml"/>
  <worldbody>
    <geom name="obstacle_pillar_1" type="cylinder" pos="2.5 2.0 1.5" size="0.25 1.5" material="obstacle"/>
    <geom name="obstacle_pillar_2" type="cylinder" pos="2.0 5.0 1.5" size="0.25 1.5" material="obstacle"/>
    <geom name="obstacle_pillar_3" type="cylinder" pos="5.0 2.5 1.5" size="0.25 1.5" material="obstacle"/>
    <geom name="obstacle_pillar_4" type="cylinder" pos="5.0 5.0 1.5" size="0.3 1.5" material="obstacle"/>
    <geom name="obstacle_pillar_5" type="cylinder" pos="7.5 5.5 1.5" size="0.25 1.5" material="obstacle"/>
    <geom name="obstacle_pillar_6" type="cylinder" pos="5.5 7.5 1.5" size="0.25 1.5" material="obstacle"/>
    <geom name="obstacle_pillar_7" type="cylinder" pos="8.0 8.0 1.5" size="0.2 1.5" material="obstacle"/>
    <geom name="obstacle_pillar_8" type="cylinder" pos="3.0 8.0 1.5" size="0.2 1.5" material="obstacle"/>
    <geom name="obstacle_crate_1" type="box" pos="3.6 3.6 0.75" size="0.6 0.4 0.75" euler="0 0 0.785" material="obstacle_dark"/>
    <geom name="obstacle_crate_2" type="box" pos="6.5 3.5 0.5" size="0.5 0.5 0.5" material="obstacle_dark"/>
    <geom name="obstacle_crate_3" type="box" pos="6.5 6.5 1.0" size="0.4 0.8 1.0" euler="0 0 -0.5" material="obstacle_dark"/>
    <geom name="obstacle_crate_4" type="box" pos="1.5 7.0 0.6" size="0.5 0.6 0.6" material="obstacle_dark"/>
    <geom name="obstacle_shelf" type="box" pos="8.5 2.0 1.25" size="0.3 1.2 1.25" material="obstacle_dark"/>
    <geom name="obstacle_ball" type="sphere" pos="4.0 6.5 1.6" size="0.45" material="obstacle"/>
    <geom name="obstacle_beam" type="capsule" fromto="6.0 1.0 2.3 9.0 4.0 2.3" size="0.12" material="obstacle"/>
  </worldbody>
</mujoco>
