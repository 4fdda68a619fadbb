#include "envs/pendulum/pendulum_env.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace airpilot::pendulum {
namespace {

constexpr char kMagic[9] = "AIRPEND1";
static_assert(std::is_trivially_copyable_v<Rng>);

void Write(std::ostream& out, const void* data, size_t n) {
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  if (!out) throw std::runtime_error("pendulum state: writing to the stream failed");
}

void Read(std::istream& in, void* data, size_t n) {
  in.read(static_cast<char*>(data), static_cast<std::streamsize>(n));
  if (static_cast<size_t>(in.gcount()) != n) {
    throw std::runtime_error("pendulum state truncated or unreadable");
  }
}

template <typename T>
void WriteScalar(std::ostream& out, T v) {
  Write(out, &v, sizeof(T));
}

template <typename T>
T ReadScalar(std::istream& in) {
  T v;
  Read(in, &v, sizeof(T));
  return v;
}

}  // namespace

void PendulumParams::Describe(ParamList& p) {
  p.Add("num_envs", num_envs, "", 1, 1 << 20, "number of pendulums stepped together");
  p.Add("seed", seed, "", 0, 2147483647, "env i is seeded seed + i");
  p.Add("g", g, "m/s^2", 0.0, 100.0, "gravity (Gymnasium's default 10.0)");
  p.Add("max_episode_steps", max_episode_steps, "steps", 1, 1 << 30,
        "episodes are truncated after this many steps (Pendulum-v1: 200)");
}

std::vector<ParamError> PendulumParams::Validate() const { return RangeErrorsOf(*this); }

double AngleNormalize(double x) {
  // Python's float %: fmod, then moved into the divisor's sign (here positive).
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double r = std::fmod(x + std::numbers::pi, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  return r - std::numbers::pi;
}

double StepPendulum(double g, double torque, PendulumState& s) {
  // The operations in Gymnasium's order and in double, as NumPy 1.x evaluates them (the float32
  // torque is promoted before any arithmetic), so results agree to the last bit.
  const double u = std::clamp(torque, -kMaxTorque, kMaxTorque);
  const double th = s.theta;
  const double th_dot = s.theta_dot;
  const double an = AngleNormalize(th);
  const double costs = an * an + 0.1 * (th_dot * th_dot) + 0.001 * (u * u);
  double new_th_dot =
      th_dot +
      (3.0 * g / (2.0 * kLength) * std::sin(th) + 3.0 / (kMass * (kLength * kLength)) * u) * kDt;
  new_th_dot = std::clamp(new_th_dot, -kMaxSpeed, kMaxSpeed);
  s.theta = th + new_th_dot * kDt;
  s.theta_dot = new_th_dot;
  ++s.elapsed_steps;
  return -costs;
}

void ResetPendulum(PendulumState& s) {
  s.theta = s.rng.Uniform(-std::numbers::pi, std::numbers::pi);
  s.theta_dot = s.rng.Uniform(-1.0, 1.0);
  s.elapsed_steps = 0;
}

void PendulumObservation(const PendulumState& s, float* observation) {
  observation[0] = static_cast<float>(std::cos(s.theta));
  observation[1] = static_cast<float>(std::sin(s.theta));
  observation[2] = static_cast<float>(s.theta_dot);
}

namespace {

PendulumParams CheckedParams(const PendulumParams& params) {
  const std::vector<ParamError> errors = params.Validate();
  if (!errors.empty()) {
    std::string message = "invalid pendulum parameters:";
    for (const ParamError& e : errors) message += " " + e.key + ": " + e.message + ";";
    throw std::invalid_argument(message);
  }
  return params;
}

PendulumParams MakeParams(int num_envs, int seed) {
  PendulumParams p;
  p.num_envs = num_envs;
  p.seed = seed;
  return p;
}

}  // namespace

PendulumVecEnv::PendulumVecEnv(const PendulumParams& params)
    : params_(CheckedParams(params)), states_(params.num_envs) {
  const int n = params_.num_envs;
  observations_ = BatchMatrix::Zero(n, kObservationSize);
  final_observations_ = BatchMatrix::Zero(n, kObservationSize);
  rewards_ = Eigen::VectorXf::Zero(n);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  Seed(params_.seed);
  for (int i = 0; i < n; ++i) PendulumObservation(states_[i], observations_.row(i).data());
}

PendulumVecEnv::PendulumVecEnv(int num_envs, int seed)
    : PendulumVecEnv(MakeParams(num_envs, seed)) {}

void PendulumVecEnv::Seed(int seed) {
  params_.seed = seed;
  for (int i = 0; i < num_envs(); ++i) {
    states_[i].rng.Seed(static_cast<uint64_t>(seed) + static_cast<uint64_t>(i));
  }
}

void PendulumVecEnv::Reset() {
  for (int i = 0; i < num_envs(); ++i) {
    ResetPendulum(states_[i]);
    PendulumObservation(states_[i], observations_.row(i).data());
    rewards_(i) = 0.0f;
    terminated_[i] = truncated_[i] = 0;
  }
}

void PendulumVecEnv::Step(const BatchMatrix& actions) {
  if (actions.rows() != num_envs() || actions.cols() != kActionSize) {
    throw std::invalid_argument("PendulumVecEnv::Step: actions must be num_envs x 1");
  }
  for (int i = 0; i < num_envs(); ++i) {
    PendulumState& s = states_[i];
    rewards_(i) = static_cast<float>(StepPendulum(params_.g, actions(i, 0), s));
    terminated_[i] = 0;  // the pendulum has no terminal state
    truncated_[i] = s.elapsed_steps >= params_.max_episode_steps;
    float* obs = observations_.row(i).data();
    PendulumObservation(s, obs);
    if (truncated_[i]) {
      final_observations_.row(i) = observations_.row(i);
      ResetPendulum(s);
      PendulumObservation(s, obs);
    }
  }
}

void PendulumVecEnv::SetState(int i, double theta, double theta_dot, int elapsed_steps) {
  states_.at(i).theta = theta;
  states_[i].theta_dot = theta_dot;
  states_[i].elapsed_steps = elapsed_steps;
  PendulumObservation(states_[i], observations_.row(i).data());
}

void PendulumVecEnv::Save(std::ostream& out) const {
  Write(out, kMagic, 8);
  WriteScalar<int32_t>(out, num_envs());
  WriteScalar<int32_t>(out, params_.max_episode_steps);
  WriteScalar<double>(out, params_.g);
  WriteScalar<int32_t>(out, params_.seed);
  WriteScalar<uint32_t>(out, sizeof(Rng));
  for (const PendulumState& s : states_) {
    WriteScalar(out, s.theta);
    WriteScalar(out, s.theta_dot);
    WriteScalar<int32_t>(out, s.elapsed_steps);
    Write(out, &s.rng, sizeof(Rng));
  }
  const size_t n = static_cast<size_t>(num_envs());
  Write(out, observations_.data(), sizeof(float) * n * kObservationSize);
  Write(out, final_observations_.data(), sizeof(float) * n * kObservationSize);
  Write(out, rewards_.data(), sizeof(float) * n);
  Write(out, terminated_.data(), n);
  Write(out, truncated_.data(), n);
}

void PendulumVecEnv::Load(std::istream& in) {
  char magic[8];
  Read(in, magic, 8);
  if (std::memcmp(magic, kMagic, 8) != 0) throw std::runtime_error("not a pendulum state");
  const int32_t n = ReadScalar<int32_t>(in);
  const int32_t max_steps = ReadScalar<int32_t>(in);
  const double g = ReadScalar<double>(in);
  const int32_t seed = ReadScalar<int32_t>(in);
  if (n != num_envs() || max_steps != params_.max_episode_steps) {
    throw std::runtime_error("pendulum state for " + std::to_string(n) + " envs of " +
                             std::to_string(max_steps) + " steps; this env has " +
                             std::to_string(num_envs()) + " of " +
                             std::to_string(params_.max_episode_steps));
  }
  if (ReadScalar<uint32_t>(in) != sizeof(Rng)) {
    throw std::runtime_error("pendulum state: random state of another size");
  }
  // Into copies, so that a stream that fails half-way leaves this env as it was.
  std::vector<PendulumState> states(n);
  for (PendulumState& s : states) {
    s.theta = ReadScalar<double>(in);
    s.theta_dot = ReadScalar<double>(in);
    s.elapsed_steps = ReadScalar<int32_t>(in);
    Read(in, &s.rng, sizeof(Rng));
  }
  BatchMatrix observations(n, kObservationSize), final_observations(n, kObservationSize);
  Eigen::VectorXf rewards(n);
  std::vector<uint8_t> terminated(n), truncated(n);
  Read(in, observations.data(), sizeof(float) * n * kObservationSize);
  Read(in, final_observations.data(), sizeof(float) * n * kObservationSize);
  Read(in, rewards.data(), sizeof(float) * n);
  Read(in, terminated.data(), n);
  Read(in, truncated.data(), n);
  params_.g = g;
  params_.seed = seed;
  states_ = std::move(states);
  observations_ = std::move(observations);
  final_observations_ = std::move(final_observations);
  rewards_ = std::move(rewards);
  terminated_ = std::move(terminated);
  truncated_ = std::move(truncated);
}

}  // namespace airpilot::pendulum
