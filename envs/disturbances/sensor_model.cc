#include "envs/disturbances/sensor_model.h"

#include <algorithm>
#include <stdexcept>

namespace airpilot::disturbances {
namespace {

void AddNoise(Eigen::Vector3d& v, double std, Rng& rng) {
  if (std <= 0.0) return;
  for (int i = 0; i < 3; ++i) v[i] += std * rng.Normal();
}

}  // namespace

void SensorModel::Configure(const DisturbanceParams& params, double physics_dt) {
  Configure(params.LatencySteps(physics_dt), params.Noise());
}

void SensorModel::Configure(int latency_steps, const NoiseStds& noise) {
  buffer_.assign(static_cast<size_t>(std::max(latency_steps, 0)) + 1, Measurement{});
  head_ = 0;
  noise_ = noise;
  perfect_ = latency_steps <= 0 && noise.position <= 0.0 && noise.velocity <= 0.0 &&
             noise.attitude <= 0.0 && noise.rate <= 0.0;
}

void SensorModel::Reset(const Measurement& initial) {
  std::fill(buffer_.begin(), buffer_.end(), initial);
  head_ = 0;
}

Measurement SensorModel::Update(const Measurement& truth, Rng& rng) {
  // Perfect sensing, the default: nothing to delay or perturb, and no random numbers drawn.
  if (perfect_) return truth;
  const int size = static_cast<int>(buffer_.size());
  head_ = head_ + 1 == size ? 0 : head_ + 1;
  buffer_[head_] = truth;
  const int oldest = head_ + 1 == size ? 0 : head_ + 1;
  Measurement m = buffer_[oldest];

  AddNoise(m.position, noise_.position, rng);
  AddNoise(m.velocity, noise_.velocity, rng);
  if (noise_.attitude > 0.0) {
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    AddNoise(delta, noise_.attitude, rng);
    const double angle = delta.norm();
    if (angle > 0.0) {
      m.attitude =
          (m.attitude * Eigen::Quaterniond(Eigen::AngleAxisd(angle, delta / angle))).normalized();
    }
  }
  AddNoise(m.body_rates, noise_.rate, rng);
  return m;
}

void SensorModel::Write(BinaryWriter& out) const {
  out.Tag("SENS");
  out.Scalar<int64_t>(static_cast<int64_t>(buffer_.size()));
  for (const Measurement& m : buffer_) out.Field(m);
  out.Scalar(head_);
  out.Field(noise_);
  out.Scalar<uint8_t>(perfect_);
}

void SensorModel::Read(BinaryReader& in) {
  in.Tag("SENS");
  const int64_t n = in.Scalar<int64_t>("sensor buffer size");
  if (n < 1 || n > (1 << 20)) throw std::runtime_error("checkpoint corrupt: sensor buffer size");
  // Within the capacity sized at Configure, as at an episode's reset: no allocation.
  buffer_.resize(static_cast<size_t>(n));
  for (Measurement& m : buffer_) in.Field(m, "sensor measurement");
  head_ = in.Scalar<int>("sensor head");
  in.Field(noise_, "sensor noise");
  perfect_ = in.Scalar<uint8_t>("sensor perfect") != 0;
}

}  // namespace airpilot::disturbances
