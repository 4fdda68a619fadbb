# The fixed controllers, the paper's PID and the gain tuner: Eigen only.
airpilot_library(airpilot_agents
  SOURCES fixed_controllers.cc gain_tuner.cc paper_pid_controller.cc
  HEADERS controller.h fixed_controllers.h gain_tuner.h paper_pid_controller.h
  DEPS airpilot_common Eigen3::Eigen)
