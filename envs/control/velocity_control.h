// VelocityControl: velocity setpoint + velocity estimate (m/s, NED) -> PID -> acceleration
// setpoint (m/s^2, NED) -> AccelerationToThrust -> saturated thrust vector (normalised, NED),
// with PX4's two anti-windup schemes closing the loop from the thrust actually produced.
#pragma once

#include <Eigen/Core>

#include "envs/control/acceleration_to_thrust.h"
#include "envs/control/cascade_params.h"
#include "envs/control/filters.h"

namespace airpilot::control {

struct VelocityControlOutput {
  Eigen::Vector3d acceleration_sp = Eigen::Vector3d::Zero();  // m/s^2, NED (before saturation)
  Eigen::Vector3d thrust_sp = Eigen::Vector3d::Zero();        // normalised, NED, saturated
};

class VelocityControl {
 public:
  explicit VelocityControl(const CascadeParams& params);

  // Clears the integrator and the derivative filter.
  void Reset();

  // acc_sp = Kp (vel_sp - vel) + integral - Kd LPF(d vel / dt), per axis (NED). dt (s) is the
  // position-loop period. Then, as PX4:
  //  - vertical: the integrator stops while the thrust sits at MPC_THR_MIN / MPC_THR_MAX and the
  //    error pushes further, and |int_z| <= g;
  //  - horizontal: tracking anti-windup, the error reduced by (2 / Kp_xy) (acc_sp_xy - acc_xy)
  //    where acc_xy is the acceleration the saturated thrust produces, whenever that is smaller.
  // Non-finite setpoint or velocity components give that axis no P/D feedback this call and leave
  // the integrator and filter as they are, so that nothing non-finite comes out.
  VelocityControlOutput Update(const Eigen::Vector3d& velocity_sp, const Eigen::Vector3d& velocity,
                               double dt, const AccelerationToThrust& to_thrust);

  // Keeps the thrust continuous when the hover thrust changes from old_hover to new_hover by
  // moving the vertical integrator (PX4 updateHoverThrust). No-op before the first Update.
  void OnHoverThrustChange(double old_hover, double new_hover);

  const Eigen::Vector3d& integral() const { return integral_; }                    // m/s^2
  const Eigen::Vector3d& velocity_derivative() const { return vel_dot_.state(); }  // m/s^2

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.gain_p_, s.gain_i_, s.gain_d_, s.integral_, s.vel_dot_, s.last_velocity_,
          s.has_last_velocity_, s.last_acc_sp_z_, s.has_run_);
  }

 private:
  Eigen::Vector3d gain_p_;
  Eigen::Vector3d gain_i_;
  Eigen::Vector3d gain_d_;

  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  AlphaFilter<Eigen::Vector3d> vel_dot_;  // low-passed velocity derivative, m/s^2
  Eigen::Vector3d last_velocity_ = Eigen::Vector3d::Zero();
  bool has_last_velocity_ = false;
  double last_acc_sp_z_ = 0.0;
  bool has_run_ = false;
};

}  // namespace airpilot::control
