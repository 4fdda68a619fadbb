// MotorModel (plant side, used by the env, not by the Cascade): motor commands u in [0, 1] ->
// rotor speed reference -> first-order lag -> rotor speeds (rad/s) -> thrust (N) and reaction
// torque (N m) per rotor, as Gazebo-classic's gazebo_motor_model with PX4's SITL scaling.
#pragma once

#include <Eigen/Core>

namespace airpilot::control {

// An airframe's rotor (its airframe.toml [rotor], models/airframes/README.md). The defaults are
// the Clover / Iris Gazebo rotor, for the control laws' unit tests; the env takes the airframe's.
struct RotorParams {
  double motor_constant = 8.54858e-6;  // N / (rad/s)^2: thrust = k w |w|
  double moment_constant = 0.06;       // m: reaction torque magnitude per newton of thrust
  double time_constant_up = 0.0125;    // s, while the rotor speeds up
  double time_constant_down = 0.025;   // s, while it slows down
  double max_rot_velocity = 1100.0;    // rad/s
  double command_scale = 1000.0;       // rad/s per unit command
  double command_offset = 100.0;       // rad/s at u = 0 (armed idle)
  // m/s: thrust x (1 - |v_axial| / this), Gazebo classic's axial-speed loss (25); inf for none.
  double axial_thrust_speed = 25.0;

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.motor_constant, s.moment_constant, s.time_constant_up, s.time_constant_down,
          s.max_rot_velocity, s.command_scale, s.command_offset, s.axial_thrust_speed);
  }
};

class MotorModel {
 public:
  explicit MotorModel(const RotorParams& params);

  // Sets the rotor speeds (rad/s), clamped to [0, max_rot_velocity].
  void Reset(const Eigen::Vector4d& rot_velocity);

  // w_ref = command_scale * u + command_offset, clamped to [0, max_rot_velocity]; each rotor
  // then follows w += (1 - exp(-dt / tau)) (w_ref - w), exact for a constant reference over the
  // step, tau = time_constant_up when w_ref > w, else time_constant_down (Gazebo's filter).
  // Non-finite commands count as 0; dt (s) <= 0 or non-finite leaves the state as is.
  void Update(const Eigen::Vector4d& command_u, double dt);

  const Eigen::Vector4d& rot_velocity() const { return rot_velocity_; }  // rad/s

  // Per-rotor thrust (N) along the rotor axis: k w |w| (1 - |v_axial| / axial_thrust_speed), the
  // scale clamped to [0, 1] as Gazebo does (it uses the magnitude of the air speed along the axis).
  Eigen::Vector4d Thrust(const Eigen::Vector4d& axial_speed = Eigen::Vector4d::Zero()) const;

  // Per-rotor reaction-torque magnitude (N m): moment_constant * k w |w|. Gazebo computes it
  // from the thrust before the axial-speed scaling. It acts about the rotor axis opposite to the
  // rotor's spin; the caller applies that sign.
  Eigen::Vector4d ReactionTorque() const;

  // Command u in [0, 1] at which four rotors at steady state carry mass * g (kg, m/s^2): the ideal
  // hover-thrust estimate (MPC_USE_HTE). Clamped to [0, 1].
  double HoverCommand(double mass, double g) const;

  void set_params(const RotorParams& params);
  const RotorParams& params() const { return params_; }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.params_, s.rot_velocity_, s.cached_dt_, s.alpha_up_, s.alpha_down_);
  }

 private:
  RotorParams params_;
  Eigen::Vector4d rot_velocity_ = Eigen::Vector4d::Zero();
  // exp(-dt / tau) for the last dt, so that a fixed physics step costs no exp().
  double cached_dt_ = -1.0;
  double alpha_up_ = 0.0;
  double alpha_down_ = 0.0;
};

}  // namespace airpilot::control
