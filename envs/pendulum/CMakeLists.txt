# Gymnasium's Pendulum-v1 in C++: a single env on the generic VecEnv.
airpilot_library(airpilot_pendulum
  SOURCES pendulum_env.cc
  HEADERS pendulum_env.h
  DEPS airpilot_envcore airpilot_common Eigen3::Eigen)
