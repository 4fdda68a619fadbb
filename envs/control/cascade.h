// Cascade: vehicle state (NED/FRD) + position or velocity setpoint -> position P -> velocity PID ->
// thrust vector and attitude setpoint -> attitude P -> rate PID -> quad-X allocation -> motor
// commands in [0, 1], each loop at its own rate, driven by Update() once per physics step (or
// UpdateTogether() for several cascades at once, loop by loop across them).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "envs/control/acceleration_to_thrust.h"
#include "envs/control/attitude_control.h"
#include "envs/control/cascade_params.h"
#include "envs/control/control_allocation.h"
#include "envs/control/position_control.h"
#include "envs/control/rate_control.h"
#include "envs/control/velocity_control.h"

namespace airpilot::control {

// Everything in PX4's frames: world NED, body FRD. Units SI, angles in radians.
struct VehicleState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            // m, NED
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            // m/s, NED
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD -> world NED
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();          // rad/s, FRD
};

// QuadGeometry (rotor layout, PX4 motor order) and QuadXGeometry() live in control_allocation.h.

// What the loops produced on the last Update, for logs, tests and the env's info.
struct CascadeOutputs {
  Eigen::Vector3d velocity_setpoint = Eigen::Vector3d::Zero();      // m/s, NED (after limits)
  Eigen::Vector3d acceleration_setpoint = Eigen::Vector3d::Zero();  // m/s^2, NED
  Eigen::Vector3d thrust_setpoint = Eigen::Vector3d::Zero();        // normalised, NED (z < 0 lifts)
  Eigen::Quaterniond attitude_setpoint = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rate_setpoint = Eigen::Vector3d::Zero();  // rad/s, FRD
  Eigen::Vector3d torque_setpoint =
      Eigen::Vector3d::Zero();                       // normalised (1 = full authority), FRD
  Eigen::Vector4d motors = Eigen::Vector4d::Zero();  // [0, 1], PX4 motor order
  bool motors_saturated = false;  // the motors do not produce the asked torque or thrust

  double yaw_setpoint = 0.0;  // rad, NED, the one in use (after hold / sanitising)
  double hover_thrust = 0.0;  // normalised, the one in use
  // Allocator feedback to the rate loop: true where the achieved torque is below (positive) or
  // above (negative) the asked one, per FRD axis.
  std::array<bool, 3> saturation_positive = {false, false, false};
  std::array<bool, 3> saturation_negative = {false, false, false};
  // Which loops ran on the last Update.
  bool position_loop_ran = false;
  bool attitude_loop_ran = false;
  bool rate_loop_ran = false;

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.velocity_setpoint, s.acceleration_setpoint, s.thrust_setpoint, s.attitude_setpoint,
          s.rate_setpoint, s.torque_setpoint, s.motors, s.motors_saturated, s.yaw_setpoint,
          s.hover_thrust, s.saturation_positive, s.saturation_negative, s.position_loop_ran,
          s.attitude_loop_ran, s.rate_loop_ran);
  }
};

class Cascade {
 public:
  // physics_rate_hz is the rate Update() is called at; params must pass Validate() for it.
  Cascade(const CascadeParams& params, const QuadGeometry& geometry, double physics_rate_hz);

  // Clears integrators, filters and loop phases; setpoint becomes "hold current position".
  // (Position and yaw are captured on the next Update, from its state; the hover thrust is kept.)
  void Reset();

  // The stock PX4 position controller: position setpoint (m, NED), velocity feed-forward zero.
  // Non-finite position: hold the current position; non-finite yaw: hold the current yaw.
  void SetPositionSetpoint(const Eigen::Vector3d& position_ned, double yaw);
  // The same with a velocity feed-forward (m/s, NED; non-finite: zero), as PX4 takes a
  // trajectory setpoint's position and velocity together: vel_sp = vel_ff + Kp (pos_sp - pos).
  void SetPositionSetpoint(const Eigen::Vector3d& position_ned,
                           const Eigen::Vector3d& velocity_ff_ned, double yaw);
  // Offboard velocity setpoint (position bits ignored): the position P term adds nothing.
  // Non-finite velocity: zero velocity; non-finite yaw: hold the current yaw.
  void SetVelocitySetpoint(const Eigen::Vector3d& velocity_ned, double yaw);
  // Hover thrust (normalised) used by acceleration-to-thrust, e.g. the ideal estimator's value;
  // the caller decides (MPC_USE_HTE) whether to call it. Clamped to [MPC_THR_MIN, MPC_THR_MAX],
  // non-finite ignored; the velocity integrator is moved so that the thrust stays continuous.
  void SetHoverThrust(double hover_thrust);

  // Advances one physics step; runs each loop whose turn it is. Returns the motor commands.
  const Eigen::Vector4d& Update(const VehicleState& state);
  // Update() of n cascades, each with its state: the same numbers, loop by loop across them.
  static void UpdateTogether(Cascade* const* cascades, const VehicleState* const* states, int n);

  const CascadeOutputs& outputs() const { return outputs_; }

  double physics_rate_hz() const { return physics_rate_hz_; }
  double hover_thrust() const { return accel_to_thrust_.hover_thrust(); }
  // Physics steps between two runs of each loop.
  int rate_loop_divider() const { return rate_div_; }
  int attitude_loop_divider() const { return att_div_; }
  int position_loop_divider() const { return pos_div_; }
  // Update() calls since Reset().
  int64_t step_count() const { return step_; }
  bool velocity_mode() const { return velocity_mode_; }

  // The laws, read-only, for tests and diagnostics.
  const PositionControl& position_control() const { return position_; }
  const VelocityControl& velocity_control() const { return velocity_; }
  const AccelerationToThrust& acceleration_to_thrust() const { return accel_to_thrust_; }
  const AttitudeControl& attitude_control() const { return attitude_; }
  const RateControl& rate_control() const { return rate_; }
  const ControlAllocation& control_allocation() const { return allocation_; }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.physics_rate_hz_, s.rate_div_, s.att_div_, s.pos_div_, s.step_, s.rate_countdown_,
          s.att_countdown_, s.pos_countdown_, s.rate_dt_, s.position_sp_, s.velocity_sp_, s.yaw_sp_,
          s.yaw_sin_, s.yaw_cos_, s.velocity_mode_, s.hold_position_pending_, s.hold_yaw_pending_,
          s.position_, s.velocity_, s.accel_to_thrust_, s.attitude_, s.rate_, s.allocation_,
          s.collective_thrust_, s.outputs_);
  }

 private:
  // The stages of Update: holds, loop phases and the position loop; the attitude loop; the
  // rate loop and allocation.
  void BeginUpdate(const VehicleState& state);
  void RunAttitudeLoop(const VehicleState& state);
  void RunRateLoop(const VehicleState& state);
  void RunPositionLoop(const VehicleState& state);
  // Sets the yaw setpoint (finite, rad) with its sine and cosine.
  void SetYaw(double yaw);

  double physics_rate_hz_;
  int rate_div_;
  int att_div_;
  int pos_div_;
  int64_t step_ = 0;
  // Physics steps until each loop runs next (0: this step): counters, not step_ % divider,
  // because an integer division per loop and step shows in the physics-rate budget.
  int rate_countdown_ = 0, att_countdown_ = 0, pos_countdown_ = 0;
  double rate_dt_ = 0.0;  // s between rate-loop runs

  // Setpoints as given (sanitised); the hold flags capture the state on the next Update.
  Eigen::Vector3d position_sp_ = Eigen::Vector3d::Zero();  // m, NED
  // m/s, NED: velocity mode's setpoint, position mode's feed-forward (zero unless given)
  Eigen::Vector3d velocity_sp_ = Eigen::Vector3d::Zero();
  double yaw_sp_ = 0.0;  // rad, NED
  // sin and cos of yaw_sp_, for the attitude setpoint of every position-loop run.
  double yaw_sin_ = 0.0, yaw_cos_ = 1.0;
  bool velocity_mode_ = false;
  bool hold_position_pending_ = true;
  bool hold_yaw_pending_ = true;

  // One object per control law; all plain values, so that copying a Cascade copies its state.
  PositionControl position_;
  VelocityControl velocity_;
  AccelerationToThrust accel_to_thrust_;
  AttitudeControl attitude_;
  RateControl rate_;
  ControlAllocation allocation_;

  // Signals between loops that run at different rates.
  double collective_thrust_ = 0.0;  // normalised magnitude of the thrust setpoint

  CascadeOutputs outputs_;
};

}  // namespace airpilot::control
