// SensorModel: true state each physics step -> fixed-capacity ring buffer (latency) -> + Gaussian
// noise (Rng) -> the Measurement the controller sees. Position and velocity in the world frame ENU,
// attitude body FLU -> world ENU, body rates in FLU; SI units.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "common/binary_io.h"
#include "common/rng.h"
#include "envs/disturbances/disturbance_params.h"

namespace airpilot::disturbances {

struct Measurement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            // m, ENU
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            // m/s, ENU
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FLU -> world ENU
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();          // rad/s, body FLU

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.position, s.velocity, s.attitude, s.body_rates);
  }
};

class SensorModel {
 public:
  // Sizes the buffer for params.LatencySteps(physics_dt) steps of delay (the only allocation) and
  // takes the noise stds. params must pass Validate() and ValidateForStep(physics_dt).
  void Configure(const DisturbanceParams& params, double physics_dt);
  // Convenience for tests and tools: a latency in whole steps and explicit stds.
  void Configure(int latency_steps, const NoiseStds& noise);

  // Fills the whole buffer with the initial state, so the first measurements of an episode are
  // the initial state (the sensor "was" there) rather than garbage.
  void Reset(const Measurement& initial);

  // Pushes this step's truth; returns the truth of latency_steps() calls ago (the Reset state
  // for the first ones) plus noise. Position, velocity and rates get independent N(0, std^2)
  // per axis; the attitude is multiplied by a small rotation exp(delta) in the body frame,
  // delta ~ N(0, std^2) per axis, as an EKF's attitude error is. A zero std draws nothing.
  Measurement Update(const Measurement& truth, Rng& rng);

  // The whole state, for checkpoints.
  void Write(BinaryWriter& out) const;
  void Read(BinaryReader& in);

  int latency_steps() const { return static_cast<int>(buffer_.size()) - 1; }
  const NoiseStds& noise() const { return noise_; }

 private:
  // buffer_[head_] is the newest sample; the oldest, buffer_[(head_ + 1) % size], is the delayed
  // one. size = latency + 1, fixed between Configure calls.
  std::vector<Measurement> buffer_ = std::vector<Measurement>(1);
  int head_ = 0;
  NoiseStds noise_;
  bool perfect_ = true;  // no latency and no noise
};

}  // namespace airpilot::disturbances
