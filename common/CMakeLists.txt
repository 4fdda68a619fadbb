# Dependency-free pieces every layer uses: the RNG, the parameter schema, checked binary I/O.
airpilot_library(airpilot_common
  SOURCES params.cc
  HEADERS binary_io.h params.h pid_gains.h rng.h
  DEPS Eigen3::Eigen)
