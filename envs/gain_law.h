// Gain law: (Kp, Ki, Kd) + error vector, its rate and integral -> Eq. 6 velocity -> Eq. 7
// normalisation -> velocity setpoint (m/s, ENU). Shared by the env's gains mode and the PID
// baselines so that every controller flies the same law.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "common/pid_gains.h"

namespace airpilot {

// Eq. 7, Velocity / (abs(Velocity) + 1) with the limit L = 1 m/s, in its two readings:
// kVector (the default) scales the whole vector, v L / (|v| + L): Eq. 6's direction is kept and the
// speed stays below L. kPerAxis applies it to each ENU component, v_i L / (|v_i| + L), as numpy
// reads abs() on an array: each component stays below L, so the speed may reach sqrt(3) L and the
// direction bends towards the diagonals.
enum class VelocityNorm { kVector, kPerAxis };  // task.velocity_norm = "vector" | "per_axis"

inline Eigen::Vector3d NormalizeVelocity(const Eigen::Vector3d& v, double limit,
                                         VelocityNorm norm = VelocityNorm::kVector) {
  if (norm == VelocityNorm::kPerAxis) return v.array() * (limit / (v.array().abs() + limit));
  return v * (limit / (v.norm() + limit));
}

// Eq. 6 on the position-error vector e = target - position: Kp e + Kd de/dt + Ki int e, then Eq. 7.
inline Eigen::Vector3d GainLawVelocity(const PidGains& g, const Eigen::Vector3d& error,
                                       const Eigen::Vector3d& error_rate,
                                       const Eigen::Vector3d& error_integral, double limit,
                                       VelocityNorm norm = VelocityNorm::kVector) {
  const Eigen::Vector3d v = PidLaw<Eigen::Vector3d>(g, error, error_rate, error_integral);
  return NormalizeVelocity(v, limit, norm);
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
