// MotorNoise: per-rotor thrust (N) each physics step + Rng -> T_i (1 + std N(0, 1)), clamped at 0.
// The thrust-to-weight variation of real ESCs and propellers is what this stands for; it is white
// per step because its bandwidth is above the rate loop's.
#pragma once

#include <Eigen/Core>

#include "common/rng.h"
#include "envs/disturbances/disturbance_params.h"

namespace airpilot::disturbances {

class MotorNoise {
 public:
  void Configure(const DisturbanceParams& params) { relative_std_ = params.motor_noise_std; }
  void Configure(double relative_std) { relative_std_ = relative_std; }

  // Draws four normals when enabled, none when the std is 0 (thrust returned unchanged).
  Eigen::Vector4d Apply(const Eigen::Vector4d& thrust, Rng& rng) const {
    return relative_std_ > 0.0 ? Noisy(thrust, rng) : thrust;  // inline: off by default
  }

  double relative_std() const { return relative_std_; }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.relative_std_);
  }

 private:
  Eigen::Vector4d Noisy(const Eigen::Vector4d& thrust, Rng& rng) const;
  double relative_std_ = 0.0;
};

}  // namespace airpilot::disturbances
