<!-- Narrow gap: a floor-to-ceiling wall across the room at y = 5 with one window, 1.0 m wide
     (4.5 <= x <= 5.5) and 1.0 m high (1.0 <= z <= 2.0): the only way from start to goal. With the
     drone inflated by 0.36 m the free corridor through it is 0.28 m each way. -->
<mujoco model="airpilot narrow gap">
  <include file="room_common.xml"/>
  <worldbody>
    <geom name="obstacle_wall_left" type="box" pos="2.25 5 1.5" size="2.25 0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_wall_right" type="box" pos="7.75 5 1.5" size="2.25 0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_wall_below" type="box" pos="5 5 0.5" size="0.5 0.1 0.5" material="obstacle_dark"/>
    <geom name="obstacle_wall_above" type="box" pos="5 5 2.5" size="0.5 0.1 0.5" material="obstacle_dark"/>
  </worldbody>
</mujoco>
