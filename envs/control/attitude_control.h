// AttitudeControl: attitude estimate + attitude setpoint (quaternions, body FRD -> world NED) +
// yaw-rate feed-forward -> body-rate setpoint (rad/s, FRD), PX4 v1.12-v1.14 AttitudeControl.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "envs/control/cascade_params.h"

namespace airpilot::control {

class AttitudeControl {
 public:
  explicit AttitudeControl(const CascadeParams& params);

  // Stateless (no reference model in v1.12-v1.14); present so that every law resets alike.
  void Reset() {}

  // Tilt first: the reduced setpoint turns the current thrust axis onto the desired one; the
  // remaining yaw is blended back scaled by MC_YAW_WEIGHT. qe = q^-1 qd, rate_sp =
  // 2 sign(qe_w) qe_xyz .* (MC_ROLL_P, MC_PITCH_P, MC_YAW_P / MC_YAW_WEIGHT), plus the yaw-rate
  // feed-forward (rad/s about world down) rotated into the body, each axis clamped to its
  // MC_*RATE_MAX. A non-finite estimate gives zero rates; a non-finite setpoint holds the current
  // attitude.
  Eigen::Vector3d Update(const Eigen::Quaterniond& attitude, const Eigen::Quaterniond& attitude_sp,
                         double yawspeed_ff = 0.0) const;

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.gain_p_, s.rate_limit_, s.yaw_weight_);
  }

 private:
  // The attitude error qe (canonical) by PX4's world-frame construction.
  Eigen::Quaterniond ErrorWorldFrame(const Eigen::Quaterniond& q,
                                     const Eigen::Quaterniond& qd) const;

  Eigen::Vector3d gain_p_;      // 1/s, yaw already divided by the yaw weight
  Eigen::Vector3d rate_limit_;  // rad/s
  double yaw_weight_;
};

}  // namespace airpilot::control
