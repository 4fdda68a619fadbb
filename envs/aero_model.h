// Aero: attitude + air-relative velocity + rotor speeds -> drag force (world ENU) and the axial
// airspeed that scales rotor thrust. Gazebo's rotor drag plus a quadratic body drag.
#pragma once

#include <Eigen/Core>

#include "envs/env_config.h"
#include "envs/quadrotor_model.h"

namespace airpilot {

// MuJoCo's own rotation matrix of the body (row-major, body FLU -> world ENU), read in place.
using RotationMap = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

struct AeroInput {
  RotationMap rotation;          // body FLU -> world ENU
  Eigen::Vector3d air_velocity;  // m/s, ENU: drone velocity minus wind
  Eigen::Vector4d rot_velocity;  // rad/s per rotor
};

struct AeroOutput {
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();  // N, ENU, at the centre of mass
  Eigen::Vector4d axial_speed = Eigen::Vector4d::Zero();  // m/s along each rotor axis
};

AeroOutput ComputeAero(const AeroInput& in, const QuadrotorModel& model, const ModelParams& params);

}  // namespace airpilot
