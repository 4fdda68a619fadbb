#include "envs/control/rate_control.h"

#include <algorithm>
#include <cmath>

#include "envs/control/control_math.h"

namespace airpilot::control {

RateControl::RateControl(const CascadeParams& p)
    : gain_p_(p.MC_ROLLRATE_K * p.MC_ROLLRATE_P, p.MC_PITCHRATE_K * p.MC_PITCHRATE_P,
              p.MC_YAWRATE_K * p.MC_YAWRATE_P),
      gain_i_(p.MC_ROLLRATE_K * p.MC_ROLLRATE_I, p.MC_PITCHRATE_K * p.MC_PITCHRATE_I,
              p.MC_YAWRATE_K * p.MC_YAWRATE_I),
      gain_d_(p.MC_ROLLRATE_K * p.MC_ROLLRATE_D, p.MC_PITCHRATE_K * p.MC_PITCHRATE_D,
              p.MC_YAWRATE_K * p.MC_YAWRATE_D),
      gain_ff_(p.MC_ROLLRATE_FF, p.MC_PITCHRATE_FF, p.MC_YAWRATE_FF),
      int_lim_(p.MC_RR_INT_LIM, p.MC_PR_INT_LIM, p.MC_YR_INT_LIM),
      accel_filter_(p.IMU_DGYRO_CUTOFF, Eigen::Vector3d::Zero()),
      // A cutoff of 0 passes the torque through: v1.14 has no yaw-torque filter.
      yaw_torque_filter_(p.Px4VersionKind() == Px4Version::kMain ? p.MC_YAW_TQ_CUTOFF : 0.0, 0.0) {}

void RateControl::Reset() {
  integral_.setZero();
  last_rate_.setZero();
  has_last_rate_ = false;
  accel_filter_.Reset(Eigen::Vector3d::Zero());
  angular_accel_.setZero();
  yaw_torque_filter_.Reset(0.0);
  saturation_positive_ = {false, false, false};
  saturation_negative_ = {false, false, false};
}

void RateControl::SetSaturation(const std::array<bool, 3>& positive,
                                const std::array<bool, 3>& negative) {
  saturation_positive_ = positive;
  saturation_negative_ = negative;
}

Eigen::Vector3d RateControl::Update(const Eigen::Vector3d& rate_in,
                                    const Eigen::Vector3d& rate_sp_in, double dt) {
  Eigen::Vector3d rate = rate_in;
  Eigen::Vector3d rate_sp = rate_sp_in;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(rate(i))) rate(i) = last_rate_(i);
    if (!std::isfinite(rate_sp(i))) rate_sp(i) = rate(i);
  }

  // Angular acceleration from the rate difference, low-passed (PX4 vehicle_angular_velocity);
  // zero on the first call, when there is no previous sample.
  if (has_last_rate_ && dt > 0.0) {
    angular_accel_ = accel_filter_.Update((rate - last_rate_) / dt, dt);
  }
  last_rate_ = rate;
  has_last_rate_ = true;

  const Eigen::Vector3d error = rate_sp - rate;
  Eigen::Vector3d torque = gain_p_.cwiseProduct(error) + integral_ -
                           gain_d_.cwiseProduct(angular_accel_) + gain_ff_.cwiseProduct(rate_sp);

  // Integrator after the output, as PX4 (the new value acts from the next call).
  constexpr double kIFactorRate = 400.0 * M_PI / 180.0;  // rad/s
  for (int i = 0; i < 3; ++i) {
    double e = error(i);
    // Do not push further into a direction the allocator could not deliver.
    if (saturation_positive_[i]) e = std::min(e, 0.0);
    if (saturation_negative_[i]) e = std::max(e, 0.0);
    // Weaken I for large errors, so that a flip does not wind it up (PX4's bounce-back fix).
    const double r = e / kIFactorRate;
    const double i_factor = std::max(0.0, 1.0 - r * r);
    const double next = integral_(i) + i_factor * gain_i_(i) * e * dt;
    if (std::isfinite(next) && dt > 0.0) integral_(i) = Constrain(next, -int_lim_(i), int_lim_(i));
  }

  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(torque(i))) torque(i) = 0.0;
  }
  // Yaw torque comes from rotor-speed differences, whose fast part mostly excites the motors
  // (PX4 main's reason for the filter).
  torque(2) = yaw_torque_filter_.Update(torque(2), dt);
  return torque;
}

}  // namespace airpilot::control
