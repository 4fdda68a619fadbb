// Gain law: (Kp, Ki, Kd) + error vector, its rate and integral -> Eq. 6 velocity -> Eq. 7
// normalisation -> velocity setpoint (m/s, ENU). Shared by the env's gains mode and the PID
// baselines so that every controller flies the same law.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "common/pid_gains.h"

namespace airpilot {

// Eq. 7 made a vector law: v * L / (|v| + L). With L = 1 m/s this is the paper's
// Velocity / (abs(Velocity) + 1); the direction of Eq. 6 is kept and the magnitude stays below L.
inline Eigen::Vector3d NormalizeVelocity(const Eigen::Vector3d& v, double limit) {
  return v * (limit / (v.norm() + limit));
}

// Eq. 6 on the position-error vector e = target - position: Kp e + Kd de/dt + Ki int e.
inline Eigen::Vector3d GainLawVelocity(const PidGains& g, const Eigen::Vector3d& error,
                                       const Eigen::Vector3d& error_rate,
                                       const Eigen::Vector3d& error_integral, double limit) {
  return NormalizeVelocity(g.kp * error + g.kd * error_rate + g.ki * error_integral, limit);
}

// A raw action component into [-1, 1]: clipped (as a Gym Box action) or squashed by tanh.
inline double SquashAction(double a, bool use_tanh) {
  if (use_tanh) return std::tanh(a);
  return a < -1.0 ? -1.0 : (a > 1.0 ? 1.0 : a);
}

// [-1, 1] -> [lo, hi], linearly.
inline double ScaleToRange(double unit, double lo, double hi) {
  return lo + 0.5 * (unit + 1.0) * (hi - lo);
}

}  // namespace airpilot
