// PidGains: the gains of the AirPilot gain law (Kp, Ki, Kd) and their bounds: one type for the
// env's gains mode, the fixed, tuned and steady-state baselines, and the recorded trajectories.
#pragma once

namespace airpilot {

struct PidGains {
  double kp = 0.0;  // 1/s
  double ki = 0.0;  // 1/s^2
  double kd = 0.0;  // dimensionless
};

// The box of gains the env's gains mode maps [-1, 1] onto (TaskParams::gain_bounds).
struct PidGainBounds {
  PidGains min;
  PidGains max;
};

}  // namespace airpilot
