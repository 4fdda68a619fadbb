// RateControl: body-rate estimate + body-rate setpoint (rad/s, FRD) + the allocator's saturation
// flags -> PID with feed-forward -> normalised torque setpoint (FRD), PX4 rate_control +
// mc_rate_control, with the D term on the angular acceleration low-passed to first order as
// vehicle_angular_velocity does (v1.13+), and the yaw-torque low-pass of PX4 main when modelled.
#pragma once

#include <Eigen/Core>
#include <array>

#include "envs/control/cascade_params.h"
#include "envs/control/filters.h"

namespace airpilot::control {

class RateControl {
 public:
  explicit RateControl(const CascadeParams& params);

  // Clears the integrator, the filters and the saturation flags.
  void Reset();

  // Per axis, true where the allocator could not deliver the torque asked in that direction
  // (positive: achieved < asked). The integrator will not grow further in that direction.
  void SetSaturation(const std::array<bool, 3>& positive, const std::array<bool, 3>& negative);

  // torque = P e + I - D LPF(d rate / dt) + FF rate_sp, e = rate_sp - rate, with P, I, D scaled
  // by MC_*RATE_K (FF is not, as in PX4); LPF is first order at IMU_DGYRO_CUTOFF. The integrator
  // grows by max(0, 1 - (e / 400 deg/s)^2) I e dt, clamped to +-MC_*_INT_LIM. With px4_version =
  // main, yaw torque then passes a first-order low-pass at MC_YAW_TQ_CUTOFF (v1.14 has none).
  // dt (s) is the rate-loop period. Non-finite rate
  // components hold their last finite value, non-finite setpoints track the rate (zero error), and
  // non-finite torques are output as zero (PX4).
  Eigen::Vector3d Update(const Eigen::Vector3d& rate, const Eigen::Vector3d& rate_sp, double dt);

  const Eigen::Vector3d& integral() const { return integral_; }
  const Eigen::Vector3d& angular_acceleration() const { return angular_accel_; }  // rad/s^2

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.gain_p_, s.gain_i_, s.gain_d_, s.gain_ff_, s.int_lim_, s.integral_, s.last_rate_,
          s.has_last_rate_, s.accel_filter_, s.angular_accel_, s.yaw_torque_filter_,
          s.saturation_positive_, s.saturation_negative_);
  }

 private:
  Eigen::Vector3d gain_p_;
  Eigen::Vector3d gain_i_;
  Eigen::Vector3d gain_d_;
  Eigen::Vector3d gain_ff_;
  Eigen::Vector3d int_lim_;

  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_rate_ = Eigen::Vector3d::Zero();
  bool has_last_rate_ = false;
  AlphaFilter<Eigen::Vector3d> accel_filter_;
  Eigen::Vector3d angular_accel_ = Eigen::Vector3d::Zero();
  AlphaFilter<double> yaw_torque_filter_;
  std::array<bool, 3> saturation_positive_ = {false, false, false};
  std::array<bool, 3> saturation_negative_ = {false, false, false};
};

}  // namespace airpilot::control
