<!-- Empty lab: the paper's room size class (about 10 x 10 x 3 m, its Vicon lab), no obstacles.
     The straight line from start to goal is the plan; a baseline for path following. -->
<mujoco model="airpilot empty lab">
  <include file="room_common.xml"/>
</mujoco>
