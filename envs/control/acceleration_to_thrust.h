// AccelerationToThrust: acceleration setpoint (m/s^2, NED) + hover thrust -> normalised thrust
// vector (NED, z < 0 lifts), tilt- and magnitude-limited as PX4's PositionControl; then thrust
// vector + yaw -> attitude setpoint (PX4 ControlMath::thrustToAttitude / bodyzToAttitude).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "envs/control/cascade_params.h"

namespace airpilot::control {

// Attitude (body FRD -> world NED) whose body z axis points along body_z (need not be unit) and
// whose heading is yaw (rad, NED). A zero vector gives a level attitude.
Eigen::Quaterniond BodyzToAttitude(Eigen::Vector3d body_z, double yaw);
// The same with the heading given as sin(yaw) and cos(yaw) (finite): the cascade's heading
// changes far less often than its position loop runs, so it keeps them.
Eigen::Quaterniond BodyzToAttitude(Eigen::Vector3d body_z, double sin_yaw, double cos_yaw);

// Attitude setpoint from a thrust vector (NED): the body z axis opposes the thrust.
inline Eigen::Quaterniond ThrustToAttitude(const Eigen::Vector3d& thrust_ned, double yaw) {
  return BodyzToAttitude(-thrust_ned, yaw);
}
inline Eigen::Quaterniond ThrustToAttitude(const Eigen::Vector3d& thrust_ned, double sin_yaw,
                                           double cos_yaw) {
  return BodyzToAttitude(-thrust_ned, sin_yaw, cos_yaw);
}

// Rotates unit vector body_unit towards world_unit until the angle between them is at most
// max_angle (rad) (PX4 ControlMath::limitTilt); cos_max_angle = cos(max_angle), computed once by
// the caller.
Eigen::Vector3d LimitTilt(const Eigen::Vector3d& body_unit, const Eigen::Vector3d& world_unit,
                          double max_angle, double cos_max_angle);

class AccelerationToThrust {
 public:
  explicit AccelerationToThrust(const CascadeParams& params);

  // Stateless apart from the hover thrust, which Reset() keeps (it describes the vehicle).
  void Reset() {}

  // Hover thrust (normalised) replacing MPC_THR_HOVER; clamped to [MPC_THR_MIN, MPC_THR_MAX],
  // non-finite values ignored. Returns the value now in use.
  double SetHoverThrust(double hover_thrust);
  double hover_thrust() const { return hover_thrust_; }

  // body_z = normalize(-ax, -ay, g) (MPC_ACC_DECOUPLE = 1) or normalize(-ax, -ay, g - az),
  // tilted at most MPC_TILTMAX_AIR; collective T = (az Th / g - Th) / (body_z . e_z), at most
  // -MPC_THR_MIN; result body_z * T. Not yet limited to MPC_THR_MAX: see Saturate().
  Eigen::Vector3d Convert(const Eigen::Vector3d& acceleration_sp) const;

  // Vertical priority: the vertical thrust may use all of MPC_THR_MAX except a horizontal
  // margin min(|T_xy|, MPC_THR_XY_MARG); the horizontal part gets what is left of MPC_THR_MAX.
  Eigen::Vector3d Saturate(const Eigen::Vector3d& thrust) const;

  // Horizontal acceleration (m/s^2) that a horizontal thrust produces: T_xy g / Th.
  Eigen::Vector2d ProducedAccelerationXY(const Eigen::Vector3d& thrust) const;

  double thrust_min() const { return thr_min_; }
  double thrust_max() const { return thr_max_; }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.tilt_max_, s.cos_tilt_max_, s.thr_min_, s.thr_max_, s.thr_xy_margin_, s.decouple_,
          s.hover_thrust_);
  }

 private:
  double tilt_max_;  // rad
  double cos_tilt_max_;
  double thr_min_;
  double thr_max_;
  double thr_xy_margin_;
  bool decouple_;
  double hover_thrust_;
};

}  // namespace airpilot::control
