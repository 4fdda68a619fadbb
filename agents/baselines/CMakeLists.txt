# The fixed controllers and the gain tuner: Eigen only.
airpilot_library(airpilot_agents
  SOURCES fixed_controllers.cc gain_tuner.cc
  HEADERS controller.h fixed_controllers.h gain_tuner.h
  DEPS airpilot_common Eigen3::Eigen)
