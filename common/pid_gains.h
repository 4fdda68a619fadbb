// PidGains: the gains of the AirPilot gain law (Kp, Ki, Kd), their bounds and the paper's Eq. 5
// PID law: one type for the env's gains mode, the PID baselines and the recorded trajectories.
#pragma once

namespace airpilot {

struct PidGains {
  double kp = 0.0;  // 1/s
  double ki = 0.0;  // 1/s^2
  double kd = 0.0;  // dimensionless

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.kp, s.ki, s.kd);
  }
};

// The box of gains the env's gains mode maps [-1, 1] onto (TaskParams::gain_bounds).
struct PidGainBounds {
  PidGains min;
  PidGains max;
};

// The paper's Eq. 5 on the position error e: Kp e + Kd de/dt + Ki int e, before any Eq. 7
// normalisation. V is any vector type with scalar products (an Eigen vector, a double): the one
// copy of the law the env's gains mode (envs/gain_law.h) and the paper-pid baseline both use.
template <typename V>
V PidLaw(const PidGains& g, const V& error, const V& error_rate, const V& error_integral) {
  return g.kp * error + g.kd * error_rate + g.ki * error_integral;
}

}  // namespace airpilot
