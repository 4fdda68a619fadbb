# Gymnasium's Pendulum-v1 in C++.
airpilot_library(airpilot_pendulum
  SOURCES pendulum_env.cc
  HEADERS pendulum_env.h
  DEPS airpilot_ppo airpilot_common Eigen3::Eigen)
