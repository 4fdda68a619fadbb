# The float MLP, its gradients and Adam: Eigen only.
airpilot_library(airpilot_nn
  SOURCES adam.cc gradient_clipping.cc mlp.cc orthogonal_init.cc
  HEADERS adam.h gradient_clipping.h mlp.h orthogonal_init.h
  DEPS airpilot_common Eigen3::Eigen)
