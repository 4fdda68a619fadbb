#include "envs/control/acceleration_to_thrust.h"

#include <algorithm>
#include <cmath>

#include "envs/control/control_math.h"

namespace airpilot::control {

Eigen::Quaterniond BodyzToAttitude(Eigen::Vector3d body_z, double yaw) {
  if (!std::isfinite(yaw)) yaw = 0.0;
  return BodyzToAttitude(body_z, std::sin(yaw), std::cos(yaw));
}

Eigen::Quaterniond BodyzToAttitude(Eigen::Vector3d body_z, double sin_yaw, double cos_yaw) {
  if (!body_z.allFinite() || body_z.squaredNorm() < 1e-12) body_z = Eigen::Vector3d::UnitZ();
  body_z.normalize();

  // Desired heading's y axis in the horizontal plane; body x is orthogonal to it and to body z.
  const Eigen::Vector3d y_c(-sin_yaw, cos_yaw, 0.0);
  Eigen::Vector3d body_x = y_c.cross(body_z);
  // Keep the nose to the front while inverted.
  if (body_z(2) < 0.0) body_x = -body_x;
  if (std::fabs(body_z(2)) < 1e-6) {
    // Thrust in the horizontal plane: heading is undefined, point body x down (as PX4).
    body_x = Eigen::Vector3d::UnitZ();
  }
  body_x.normalize();
  const Eigen::Vector3d body_y = body_z.cross(body_x);

  Eigen::Matrix3d r;
  r.col(0) = body_x;
  r.col(1) = body_y;
  r.col(2) = body_z;
  return Normalized(Eigen::Quaterniond(r));
}

Eigen::Vector3d LimitTilt(const Eigen::Vector3d& body_unit, const Eigen::Vector3d& world_unit,
                          double max_angle, double cos_max_angle) {
  const double dot = Constrain(body_unit.dot(world_unit), -1.0, 1.0);
  // Within the limit PX4's rotation by the angle itself gives body_unit back (to rounding):
  // no acos, sin and cos for the common case.
  if (dot >= cos_max_angle) return body_unit;
  const double angle = std::min(std::acos(dot), max_angle);
  Eigen::Vector3d rejection = body_unit - dot * world_unit;
  // Exactly parallel: any horizontal direction will do; PX4 takes x.
  if (rejection.squaredNorm() < 1e-12) rejection = Eigen::Vector3d::UnitX();
  return std::cos(angle) * world_unit + std::sin(angle) * rejection.normalized();
}

AccelerationToThrust::AccelerationToThrust(const CascadeParams& params)
    : tilt_max_(params.MPC_TILTMAX_AIR * M_PI / 180.0),
      cos_tilt_max_(std::cos(tilt_max_)),
      // PX4 keeps a minimal thrust so that the thrust vector always defines an attitude.
      thr_min_(std::max(params.MPC_THR_MIN, 1e-3)),
      thr_max_(params.MPC_THR_MAX),
      thr_xy_margin_(params.MPC_THR_XY_MARG),
      // v1.14 has no MPC_ACC_DECOUPLE: its law is the decoupled one.
      decouple_(params.Px4VersionKind() == Px4Version::kV1_14 || params.MPC_ACC_DECOUPLE != 0),
      hover_thrust_(params.MPC_THR_HOVER) {}

double AccelerationToThrust::SetHoverThrust(double hover_thrust) {
  if (std::isfinite(hover_thrust)) hover_thrust_ = Constrain(hover_thrust, thr_min_, thr_max_);
  return hover_thrust_;
}

Eigen::Vector3d AccelerationToThrust::Convert(const Eigen::Vector3d& acc) const {
  // Specific force along z that the tilt is computed for: gravity only when decoupled, so that a
  // climb or descent command does not change the tilt for a given horizontal acceleration.
  double z_specific_force = -kGravity;
  if (!decouple_) z_specific_force += acc(2);
  const Eigen::Vector3d e_z = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d body_z(-acc(0), -acc(1), -z_specific_force);
  body_z = body_z.squaredNorm() > 1e-12 ? body_z.normalized() : e_z;
  body_z = LimitTilt(body_z, e_z, tilt_max_, cos_tilt_max_);

  // Hover thrust makes exactly g: T_z = az Th / g - Th (NED, negative lifts).
  const double thrust_ned_z = acc(2) * (hover_thrust_ / kGravity) - hover_thrust_;
  const double cos_tilt = e_z.dot(body_z);  // > 0 as the tilt is at most 90 deg
  const double collective =
      std::min(cos_tilt > 1e-6 ? thrust_ned_z / cos_tilt : -thr_max_, -thr_min_);
  return body_z * collective;
}

Eigen::Vector3d AccelerationToThrust::Saturate(const Eigen::Vector3d& thrust) const {
  Eigen::Vector3d thr = thrust;
  const double xy_norm = thr.head<2>().norm();
  const double max_sq = thr_max_ * thr_max_;

  // Vertical thrust may use all but the horizontal margin.
  const double xy_allocated = std::min(xy_norm, thr_xy_margin_);
  const double z_max_sq = max_sq - xy_allocated * xy_allocated;
  thr(2) = std::max(thr(2), -std::sqrt(std::max(z_max_sq, 0.0)));

  // The horizontal part gets what the vertical left.
  const double xy_max_sq = max_sq - thr(2) * thr(2);
  const double xy_max = xy_max_sq > 0.0 ? std::sqrt(xy_max_sq) : 0.0;
  if (xy_norm > xy_max) thr.head<2>() *= xy_max / xy_norm;
  return thr;
}

Eigen::Vector2d AccelerationToThrust::ProducedAccelerationXY(const Eigen::Vector3d& thrust) const {
  return thrust.head<2>() * (kGravity / hover_thrust_);
}

}  // namespace airpilot::control
