#include "envs/control/motor_model.h"

#include <algorithm>
#include <cmath>

namespace airpilot::control {

MotorModel::MotorModel(const RotorParams& params) : params_(params) {}

void MotorModel::set_params(const RotorParams& params) {
  params_ = params;
  cached_dt_ = -1.0;
}

void MotorModel::Reset(const Eigen::Vector4d& rot_velocity) {
  for (int i = 0; i < 4; ++i) {
    const double w = std::isfinite(rot_velocity(i)) ? rot_velocity(i) : 0.0;
    rot_velocity_(i) = std::clamp(w, 0.0, params_.max_rot_velocity);
  }
}

void MotorModel::Update(const Eigen::Vector4d& command_u, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return;
  if (dt != cached_dt_) {
    alpha_up_ = params_.time_constant_up > 0.0 ? std::exp(-dt / params_.time_constant_up) : 0.0;
    alpha_down_ =
        params_.time_constant_down > 0.0 ? std::exp(-dt / params_.time_constant_down) : 0.0;
    cached_dt_ = dt;
  }
  // Branch-free: near hover w_ref falls either side of w at random, and a mispredicted branch
  // per rotor cost more than the rest of this loop (it runs at the physics rate).
  const double alpha[2] = {alpha_down_, alpha_up_};
  for (int i = 0; i < 4; ++i) {
    const double u = std::isfinite(command_u(i)) ? command_u(i) : 0.0;
    const double w_ref = std::min(std::max(params_.command_scale * u + params_.command_offset, 0.0),
                                  params_.max_rot_velocity);
    const double a = alpha[w_ref > rot_velocity_(i)];
    rot_velocity_(i) = a * rot_velocity_(i) + (1.0 - a) * w_ref;
  }
}

Eigen::Vector4d MotorModel::Thrust(const Eigen::Vector4d& axial_speed) const {
  Eigen::Vector4d f;
  for (int i = 0; i < 4; ++i) {
    const double w = rot_velocity_(i);
    const double v = std::isfinite(axial_speed(i)) ? std::fabs(axial_speed(i)) : 0.0;
    const double scale = std::clamp(1.0 - v / params_.axial_thrust_speed, 0.0, 1.0);
    f(i) = params_.motor_constant * w * std::fabs(w) * scale;
  }
  return f;
}

Eigen::Vector4d MotorModel::ReactionTorque() const {
  return params_.moment_constant * params_.motor_constant *
         rot_velocity_.cwiseProduct(rot_velocity_.cwiseAbs());
}

double MotorModel::HoverCommand(double mass, double g) const {
  if (!(params_.motor_constant > 0.0) || !(params_.command_scale > 0.0)) return 1.0;
  const double per_rotor = mass * g / 4.0;
  if (!(per_rotor > 0.0)) return 0.0;
  const double w = std::sqrt(per_rotor / params_.motor_constant);
  const double u = (w - params_.command_offset) / params_.command_scale;
  return std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 1.0;
}

}  // namespace airpilot::control
