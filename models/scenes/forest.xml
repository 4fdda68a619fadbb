<!-- Cluttered forest: 45 thin trees (floor to ceiling), leaning branches and bushes, laid out by
     dart throwing (Python's random, seed 6; trees at least 1.15 m apart, none within 1.3 m of the start or
     goal column). The planner threads between trees; shortcutting matters most here. -->
<mujoco model="airpilot forest">
  <include file="room_common.xml"/>
  <worldbody>
    <geom name="obstacle_tree_01" type="cylinder" pos="7.58 7.83 1.5" size="0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_02" type="cylinder" pos="2.9 0.6 1.5" size="0.11 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_03" type="cylinder" pos="4.74 7.29 1.5" size="0.09 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_04" type="cylinder" pos="7.38 3.0 1.5" size="0.12 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_05" type="cylinder" pos="7.02 4.24 1.5" size="0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_06" type="cylinder" pos="1.42 7.64 1.5" size="0.12 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_07" type="cylinder" pos="4.52 1.43 1.5" size="0.08 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_08" type="cylinder" pos="6.19 3.16 1.5" size="0.14 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_09" type="cylinder" pos="3.77 8.81 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_10" type="cylinder" pos="7.69 9.19 1.5" size="0.06 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_11" type="cylinder" pos="3.78 5.9 1.5" size="0.08 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_12" type="cylinder" pos="5.78 1.39 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_13" type="cylinder" pos="3.35 2.33 1.5" size="0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_14" type="cylinder" pos="1.82 2.45 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_15" type="cylinder" pos="6.74 0.71 1.5" size="0.12 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_16" type="cylinder" pos="0.75 3.53 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_17" type="cylinder" pos="6.5 8.43 1.5" size="0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_18" type="cylinder" pos="2.96 4.78 1.5" size="0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_19" type="cylinder" pos="1.85 3.92 1.5" size="0.08 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_20" type="cylinder" pos="8.84 3.16 1.5" size="0.06 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_21" type="cylinder" pos="6.11 5.94 1.5" size="0.07 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_22" type="cylinder" pos="7.93 1.34 1.5" size="0.11 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_23" type="cylinder" pos="8.46 4.58 1.5" size="0.12 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_24" type="cylinder" pos="4.53 3.03 1.5" size="0.12 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_25" type="cylinder" pos="1.6 5.41 1.5" size="0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_26" type="cylinder" pos="9.38 5.45 1.5" size="0.11 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_27" type="cylinder" pos="1.59 9.25 1.5" size="0.06 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_28" type="cylinder" pos="8.69 7.2 1.5" size="0.11 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_29" type="cylinder" pos="4.96 5.32 1.5" size="0.07 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_30" type="cylinder" pos="7.5 6.24 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_31" type="cylinder" pos="9.4 0.7 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_32" type="cylinder" pos="2.98 7.47 1.5" size="0.07 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_33" type="cylinder" pos="4.82 9.38 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_34" type="cylinder" pos="9.37 1.95 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_35" type="cylinder" pos="4.35 4.34 1.5" size="0.11 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_36" type="cylinder" pos="0.72 6.31 1.5" size="0.11 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_37" type="cylinder" pos="3.46 3.53 1.5" size="0.11 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_38" type="cylinder" pos="8.69 8.46 1.5" size="0.06 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_39" type="cylinder" pos="5.86 4.4 1.5" size="0.12 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_40" type="cylinder" pos="0.71 1.93 1.5" size="0.08 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_41" type="cylinder" pos="6.38 7.13 1.5" size="0.06 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_42" type="cylinder" pos="1.82 1.29 1.5" size="0.1 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_43" type="cylinder" pos="2.6 6.02 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_44" type="cylinder" pos="6.89 1.88 1.5" size="0.09 1.5" material="obstacle_dark"/>
    <geom name="obstacle_tree_45" type="cylinder" pos="0.63 8.6 1.5" size="0.13 1.5" material="obstacle_dark"/>
    <geom name="obstacle_branch_1" type="capsule" fromto="2.2 3.0 0.3 3.2 3.8 2.2" size="0.07" material="obstacle_dark"/>
    <geom name="obstacle_branch_2" type="capsule" fromto="6.0 2.0 2.6 7.0 3.5 1.2" size="0.06" material="obstacle_dark"/>
    <geom name="obstacle_branch_3" type="capsule" fromto="4.0 8.6 1.8 5.6 8.9 0.9" size="0.07" material="obstacle_dark"/>
    <geom name="obstacle_bush_1" type="sphere" pos="3.6 5.6 0.4" size="0.4" material="foliage"/>
    <geom name="obstacle_bush_2" type="sphere" pos="6.4 5.2 0.5" size="0.5" material="foliage"/>
    <geom name="obstacle_bush_3" type="sphere" pos="8.0 6.6 0.35" size="0.35" material="foliage"/>
    <geom name="obstacle_canopy" type="sphere" pos="5.2 4.4 2.5" size="0.45" material="foliage"/>
  </worldbody>
</mujoco>
