# The PX4-like cascade, one class per control law, and the rotor model: Eigen only.
airpilot_library(airpilot_control
  SOURCES acceleration_to_thrust.cc attitude_control.cc cascade.cc cascade_params.cc
      control_allocation.cc motor_model.cc position_control.cc rate_control.cc velocity_control.cc
  HEADERS acceleration_to_thrust.h attitude_control.h cascade.h cascade_params.h
      control_allocation.h control_math.h fast_trig.h filters.h motor_model.h position_control.h
      rate_control.h velocity_control.h
  DEPS airpilot_common Eigen3::Eigen)
