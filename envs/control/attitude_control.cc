#include "envs/control/attitude_control.h"

#include <cmath>

#include "envs/control/control_math.h"
#include "envs/control/fast_trig.h"

namespace airpilot::control {
namespace {

// Third column of the rotation matrix of a unit quaternion: q * (0, 0, 1), without the general
// vector rotation (this runs at the physics rate).
Eigen::Vector3d BodyZ(const Eigen::Quaterniond& q) {
  return {2.0 * (q.x() * q.z() + q.w() * q.y()), 2.0 * (q.y() * q.z() - q.w() * q.x()),
          1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y())};
}

}  // namespace

AttitudeControl::AttitudeControl(const CascadeParams& params)
    : gain_p_(params.MC_ROLL_P, params.MC_PITCH_P, params.MC_YAW_P),
      rate_limit_(params.MC_ROLLRATE_MAX * M_PI / 180.0, params.MC_PITCHRATE_MAX * M_PI / 180.0,
                  params.MC_YAWRATE_MAX * M_PI / 180.0),
      yaw_weight_(Constrain(params.MC_YAW_WEIGHT, 0.0, 1.0)) {
  // The blended yaw error is yaw_weight times the true one; compensate in the gain.
  if (yaw_weight_ > 1e-4) gain_p_(2) /= yaw_weight_;
}

// PX4's literal world-frame form, kept for thrust axes nearly opposite: there PX4 switches to the
// full attitude error by a test on the world-frame reduced rotation, which the body-frame form
// below cannot see.
Eigen::Quaterniond AttitudeControl::ErrorWorldFrame(const Eigen::Quaterniond& q,
                                                    const Eigen::Quaterniond& qd_full) const {
  const Eigen::Vector3d e_z = BodyZ(q);
  const Eigen::Vector3d e_z_d = BodyZ(qd_full);
  Eigen::Quaterniond qd_red = QuaternionFromTwoVectors(e_z, e_z_d);
  if (std::fabs(qd_red.x()) > 1.0 - 1e-5 || std::fabs(qd_red.y()) > 1.0 - 1e-5) {
    // Thrust axes exactly opposite: the full attitude error already has no yaw part.
    qd_red = qd_full;
  } else {
    qd_red = qd_red * q;
  }
  // qd = qd_red * qd_dyaw with qd_dyaw a pure rotation about z; scale its angle by the weight.
  const Eigen::Quaterniond qd_dyaw = Canonical(qd_red.conjugate() * qd_full);
  const double half_yaw = yaw_weight_ * std::atan2(qd_dyaw.z(), qd_dyaw.w());
  const Eigen::Quaterniond qd =
      qd_red * Eigen::Quaterniond(std::cos(half_yaw), 0.0, 0.0, std::sin(half_yaw));
  return Canonical(q.conjugate() * qd);
}

Eigen::Vector3d AttitudeControl::Update(const Eigen::Quaterniond& attitude,
                                        const Eigen::Quaterniond& attitude_sp,
                                        double yawspeed_ff) const {
  if (!AllFinite(attitude) || attitude.squaredNorm() < 1e-12) return Eigen::Vector3d::Zero();
  const Eigen::Quaterniond q = Normalized(attitude);
  Eigen::Quaterniond qd = q;
  if (AllFinite(attitude_sp) && attitude_sp.squaredNorm() > 1e-12) qd = Normalized(attitude_sp);

  // PX4 builds the reduced setpoint in the world frame: qd_red = R(e_z -> e_z_d) q, then the yaw
  // left over, qd_dyaw = qd_red^-1 qd, and qe = q^-1 qd_red Y(w * yaw). In the body frame the
  // same rotations need fewer products: with qf = q^-1 qd, the desired thrust axis seen from the
  // body is v = qf's third column, the reduced error is r = R(z -> v) = (1 + v_z, -v_y, v_x, 0)
  // normalised, qd_dyaw = r^-1 qf (pure yaw) and qe = r Y(w * yaw).
  // Written out in scalars: Eigen's quaternion temporaries cost shuffles and spills on this path,
  // which runs at the physics rate.
  const double fw = q.w() * qd.w() + q.x() * qd.x() + q.y() * qd.y() + q.z() * qd.z();
  const double fx = q.w() * qd.x() - q.x() * qd.w() - q.y() * qd.z() + q.z() * qd.y();
  const double fy = q.w() * qd.y() + q.x() * qd.z() - q.y() * qd.w() - q.z() * qd.x();
  const double fz = q.w() * qd.z() - q.x() * qd.y() + q.y() * qd.x() - q.z() * qd.w();
  const double vx = 2.0 * (fx * fz + fw * fy), vy = 2.0 * (fy * fz - fw * fx);
  const double vz = 1.0 - 2.0 * (fx * fx + fy * fy);
  // Thrust axes more than about 177 deg apart: PX4's corner-case switch may apply.
  constexpr double kNearlyOpposite = -1.0 + 1e-3;
  Eigen::Quaterniond qe;
  if (vz > kNearlyOpposite) {
    // r unnormalised, (a, b, c) = (1 + v_z, -v_y, v_x): the yaw angle below does not depend on
    // the scale, so the square root and its division stay off the critical path.
    const double a = 1.0 + vz, b = -vy, c = vx;
    const double inv_norm = 1.0 / std::sqrt(2.0 * a);  // |(a, b, c)| = sqrt(2 a) as |v| = 1
    // w and z of r^-1 qf (scaled by |r|); its x and y vanish.
    double yaw_w = a * fw + b * fx + c * fy;
    double yaw_z = a * fz - b * fy + c * fx;
    if (yaw_w < 0.0) yaw_w = -yaw_w, yaw_z = -yaw_z;  // the short way round (Canonical)
    // PX4 writes cos(w acos(qw)) and sin(w asin(qz)); for the canonical pure-yaw quaternion both
    // are the half angle atan2(qz, qw).
    double s, co;
    SinCosQuarterTurn(yaw_weight_ * Atan2RightHalfPlane(yaw_z, yaw_w), s, co);
    s *= inv_norm, co *= inv_norm;
    qe = Canonical(Eigen::Quaterniond(a * co, b * co + c * s, c * co - b * s, a * s));
  } else {
    qe = ErrorWorldFrame(q, qd);
  }

  // 2 * imag of the canonical error is the sin(angle/2)-scaled axis.
  double rate[3] = {2.0 * qe.x() * gain_p_(0), 2.0 * qe.y() * gain_p_(1),
                    2.0 * qe.z() * gain_p_(2)};

  // Yaw-rate feed-forward about world z, expressed in the body: last column of R^T.
  if (yawspeed_ff != 0.0 && std::isfinite(yawspeed_ff)) {  // zero adds nothing: skip the rotation
    const Eigen::Vector3d ff = (q.conjugate() * Eigen::Vector3d::UnitZ()) * yawspeed_ff;
    for (int i = 0; i < 3; ++i) rate[i] += ff(i);
  }

  // Scalars to the end: a vector stored by halves and read back whole stalls the store buffer.
  for (int i = 0; i < 3; ++i) {
    rate[i] = std::isfinite(rate[i]) ? Constrain(rate[i], -rate_limit_(i), rate_limit_(i)) : 0.0;
  }
  return Eigen::Vector3d(rate[0], rate[1], rate[2]);
}

}  // namespace airpilot::control
