# `airpilot fly`'s bridge: a PX4 vehicle's telemetry -> the env's own observation (envs/) -> an
# eval controller (agents/) -> OFFBOARD setpoints, over a link of mavlink/.
airpilot_library(airpilot_fly SOURCES fly_bridge.cc fly_control.cc
  HEADERS fly_bridge.h fly_control.h DEPS airpilot_mavlink airpilot_envs airpilot_agents airpilot_planning)
