// The low-pass filter the control laws use, as PX4 v1.14 implements them: a first-order
// AlphaFilter (BlockLowPass / AlphaFilter). A plain value (copyable, no heap), templated on double
// or a fixed-size Eigen vector.
#pragma once

#include <cmath>

namespace airpilot::control {

// First-order low-pass: sample -> y += a (sample - y), a = dt / (dt + 1 / (2 pi cutoff)).
// A cutoff <= 0 passes the input through (a = 1).
template <typename T>
class AlphaFilter {
 public:
  AlphaFilter(double cutoff_hz, const T& initial) : state_(initial) { SetCutoff(cutoff_hz); }

  void SetCutoff(double cutoff_hz) {
    time_constant_ = cutoff_hz > 0.0 ? 1.0 / (2.0 * M_PI * cutoff_hz) : 0.0;
  }
  void Reset(const T& value) { state_ = value; }

  // dt in seconds; dt <= 0 leaves the state as is.
  const T& Update(const T& sample, double dt) {
    if (dt > 0.0) {
      const double alpha = dt / (dt + time_constant_);
      state_ = state_ + alpha * (sample - state_);
    }
    return state_;
  }
  const T& state() const { return state_; }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.time_constant_, s.state_);
  }

 private:
  double time_constant_ = 0.0;  // s
  T state_;
};

}  // namespace airpilot::control
