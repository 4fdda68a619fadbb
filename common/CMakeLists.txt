# Dependency-free pieces every layer uses: the RNG, the parameter schema, checked binary I/O, the
# process launcher.
airpilot_library(airpilot_common
  SOURCES atomic_file.cc output_lock.cc params.cc process.cc
  HEADERS atomic_file.h binary_io.h errors.h output_lock.h params.h pid_gains.h process.h rng.h
      stop_token.h
  DEPS Eigen3::Eigen)
