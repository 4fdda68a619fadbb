#include "envs/control/cascade.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "envs/control/control_math.h"

namespace airpilot::control {

namespace {

// Physics steps per loop period; Validate() guarantees a whole number >= 1.
int Divider(double physics_hz, double loop_hz) {
  if (!(loop_hz > 0.0) || !(physics_hz > 0.0)) return 1;
  return std::max(1, static_cast<int>(std::lround(physics_hz / loop_hz)));
}

}  // namespace

Cascade::Cascade(const CascadeParams& params, const QuadGeometry& geometry, double physics_rate_hz)
    : physics_rate_hz_(physics_rate_hz),
      rate_div_(Divider(physics_rate_hz, params.rate_loop_hz)),
      att_div_(Divider(physics_rate_hz, params.attitude_loop_hz)),
      pos_div_(Divider(physics_rate_hz, params.position_loop_hz)),
      position_(params),
      velocity_(params),
      accel_to_thrust_(params),
      attitude_(params),
      rate_(params),
      allocation_(geometry, params.CA_ROTOR_CT, params.CA_ROTOR_KM) {
  Reset();
}

void Cascade::Reset() {
  step_ = 0;
  rate_countdown_ = att_countdown_ = pos_countdown_ = 0;
  rate_dt_ = rate_div_ / physics_rate_hz_;
  position_.Reset();
  velocity_.Reset();
  accel_to_thrust_.Reset();
  attitude_.Reset();
  rate_.Reset();
  allocation_.Reset();
  position_sp_.setZero();
  velocity_sp_.setZero();
  SetYaw(0.0);
  velocity_mode_ = false;
  hold_position_pending_ = true;
  hold_yaw_pending_ = true;
  collective_thrust_ = 0.0;
  outputs_ = CascadeOutputs{};
  outputs_.hover_thrust = accel_to_thrust_.hover_thrust();
}

void Cascade::SetPositionSetpoint(const Eigen::Vector3d& position_ned, double yaw) {
  velocity_mode_ = false;
  velocity_sp_.setZero();
  if (position_ned.allFinite()) {
    position_sp_ = position_ned;
    hold_position_pending_ = false;
  } else {
    hold_position_pending_ = true;
  }
  if (std::isfinite(yaw)) {
    SetYaw(WrapPi(yaw));
    hold_yaw_pending_ = false;
  } else {
    hold_yaw_pending_ = true;
  }
}

void Cascade::SetPositionSetpoint(const Eigen::Vector3d& position_ned,
                                  const Eigen::Vector3d& velocity_ff_ned, double yaw) {
  SetPositionSetpoint(position_ned, yaw);
  if (velocity_ff_ned.allFinite()) velocity_sp_ = velocity_ff_ned;
}

void Cascade::SetVelocitySetpoint(const Eigen::Vector3d& velocity_ned, double yaw) {
  velocity_mode_ = true;
  hold_position_pending_ = false;
  velocity_sp_ = velocity_ned.allFinite() ? velocity_ned : Eigen::Vector3d::Zero();
  if (std::isfinite(yaw)) {
    SetYaw(WrapPi(yaw));
    hold_yaw_pending_ = false;
  } else {
    hold_yaw_pending_ = true;
  }
}

void Cascade::SetYaw(double yaw) {
  yaw_sp_ = yaw;
  yaw_sin_ = std::sin(yaw);
  yaw_cos_ = std::cos(yaw);
}

void Cascade::SetHoverThrust(double hover_thrust) {
  const double old_hover = accel_to_thrust_.hover_thrust();
  const double new_hover = accel_to_thrust_.SetHoverThrust(hover_thrust);
  if (new_hover != old_hover) velocity_.OnHoverThrustChange(old_hover, new_hover);
  outputs_.hover_thrust = new_hover;
}

void Cascade::RunPositionLoop(const VehicleState& state) {
  const double dt = pos_div_ / physics_rate_hz_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Velocity mode leaves the position NaN so that the P term adds nothing (PX4 offboard). A hold
  // that could not be captured yet (non-finite state) does the same, with zero velocity.
  const Eigen::Vector3d pos_sp =
      (velocity_mode_ || hold_position_pending_) ? Eigen::Vector3d::Constant(nan) : position_sp_;
  // Position mode's feed-forward is zero unless a setpoint gave one.
  const Eigen::Vector3d vel_ff = velocity_sp_;

  const Eigen::Vector3d vel_sp =
      position_.Update(pos_sp, vel_ff, state.position, state.velocity, dt);
  const VelocityControlOutput out = velocity_.Update(vel_sp, state.velocity, dt, accel_to_thrust_);

  collective_thrust_ = out.thrust_sp.norm();
  outputs_.velocity_setpoint = vel_sp;
  outputs_.acceleration_setpoint = out.acceleration_sp;
  outputs_.thrust_setpoint = out.thrust_sp;
  outputs_.attitude_setpoint = ThrustToAttitude(out.thrust_sp, yaw_sin_, yaw_cos_);
}

const Eigen::Vector4d& Cascade::Update(const VehicleState& state) {
  Cascade* self = this;
  const VehicleState* states = &state;
  UpdateTogether(&self, &states, 1);
  return outputs_.motors;
}

void Cascade::UpdateTogether(Cascade* const* cascades, const VehicleState* const* states, int n) {
  // Loop by loop across the cascades: each one's chain of dependent arithmetic is short enough
  // for the CPU to run the next cascade's beside it.
  for (int i = 0; i < n; ++i) cascades[i]->BeginUpdate(*states[i]);
  for (int i = 0; i < n; ++i) cascades[i]->RunAttitudeLoop(*states[i]);
  for (int i = 0; i < n; ++i) cascades[i]->RunRateLoop(*states[i]);
}

void Cascade::BeginUpdate(const VehicleState& state) {
  // Holds take the state of the first Update that has a finite one.
  if (hold_position_pending_ && !velocity_mode_ && state.position.allFinite()) {
    position_sp_ = state.position;
    hold_position_pending_ = false;
  }
  if (hold_yaw_pending_ && AllFinite(state.attitude) && state.attitude.squaredNorm() > 1e-12) {
    SetYaw(YawFromQuaternion(state.attitude.normalized()));
    hold_yaw_pending_ = false;
  }
  outputs_.yaw_setpoint = yaw_sp_;

  outputs_.position_loop_ran = pos_countdown_ == 0;
  outputs_.attitude_loop_ran = att_countdown_ == 0;
  outputs_.rate_loop_ran = rate_countdown_ == 0;
  pos_countdown_ = (pos_countdown_ == 0 ? pos_div_ : pos_countdown_) - 1;
  att_countdown_ = (att_countdown_ == 0 ? att_div_ : att_countdown_) - 1;
  rate_countdown_ = (rate_countdown_ == 0 ? rate_div_ : rate_countdown_) - 1;

  if (outputs_.position_loop_ran) RunPositionLoop(state);
}

void Cascade::RunAttitudeLoop(const VehicleState& state) {
  if (outputs_.attitude_loop_ran) {
    // Yaw-rate feed-forward: zero, the yaw setpoint is a heading to hold.
    outputs_.rate_setpoint = attitude_.Update(state.attitude, outputs_.attitude_setpoint, 0.0);
  }
}

void Cascade::RunRateLoop(const VehicleState& state) {
  if (outputs_.rate_loop_ran) {
    const double dt = rate_dt_;
    // The allocator's verdict on the previous torque, as PX4's control_allocator_status.
    rate_.SetSaturation(allocation_.saturation_positive(), allocation_.saturation_negative());
    outputs_.torque_setpoint = rate_.Update(state.body_rates, outputs_.rate_setpoint, dt);
    // Only collective thrust along body z: a multirotor cannot push sideways.
    outputs_.motors = allocation_.Allocate(outputs_.torque_setpoint, -collective_thrust_);
    outputs_.motors_saturated = allocation_.saturated();
    outputs_.saturation_positive = allocation_.saturation_positive();
    outputs_.saturation_negative = allocation_.saturation_negative();
  }
  ++step_;
}

}  // namespace airpilot::control
