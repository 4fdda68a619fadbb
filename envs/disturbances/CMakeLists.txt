# Wind, gusts, sensor noise and latency, randomisation: Eigen only.
airpilot_library(airpilot_disturbances
  SOURCES disturbance_params.cc domain_randomisation.cc dryden_turbulence.cc motor_noise.cc
      sensor_model.cc wind_model.cc
  HEADERS disturbance_params.h domain_randomisation.h dryden_turbulence.h motor_noise.h
      sensor_model.h wind_model.h
  DEPS airpilot_common Eigen3::Eigen)
