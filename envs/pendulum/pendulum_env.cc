#include "envs/pendulum/pendulum_env.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/binary_io.h"
#include "common/errors.h"

namespace airpilot::pendulum {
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
    throw BadInputError(message);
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

PendulumEnv::PendulumEnv(const PendulumParams& params, uint64_t seed)
    : g_(params.g),
      spec_(core::EnvSpec::Unbounded(kObservationSize, kActionSize, params.max_episode_steps)) {
  // Gymnasium's Box bounds: cos and sin in [-1, 1], the speed and the torque clipped.
  spec_.observation_low = {-1.0f, -1.0f, static_cast<float>(-kMaxSpeed)};
  spec_.observation_high = {1.0f, 1.0f, static_cast<float>(kMaxSpeed)};
  spec_.action_low = {static_cast<float>(-kMaxTorque)};
  spec_.action_high = {static_cast<float>(kMaxTorque)};
  Seed(seed);
}

void PendulumEnv::Reset(float* observation) {
  ResetPendulum(state_);
  PendulumObservation(state_, observation);
}

core::StepResult PendulumEnv::Step(const float* action, float* observation) {
  core::StepResult r;
  r.reward = StepPendulum(g_, action[0], state_);
  r.terminated = false;  // the pendulum has no terminal state
  r.truncated = state_.elapsed_steps >= spec_.max_episode_steps;
  PendulumObservation(state_, observation);
  return r;
}

void PendulumEnv::WriteState(std::ostream& stream) const {
  BinaryWriter out(stream);
  out.Tag("PEND");
  out.Scalar(state_.theta);
  out.Scalar(state_.theta_dot);
  out.Scalar<int32_t>(state_.elapsed_steps);
  out.Field(state_.rng);
}

void PendulumEnv::ReadState(std::istream& stream) {
  BinaryReader in(stream);
  in.Tag("PEND");
  // Into a copy, so that a stream that fails half-way leaves this env as it was.
  PendulumState s;
  s.theta = in.Scalar<double>("pendulum theta");
  s.theta_dot = in.Scalar<double>("pendulum theta_dot");
  s.elapsed_steps = in.Scalar<int32_t>("pendulum elapsed steps");
  in.Field(s.rng, "pendulum rng");
  state_ = s;
}

PendulumVecEnv::PendulumVecEnv(const PendulumParams& params)
    : core::VecEnv<PendulumEnv>(core::VecEnvOptions{CheckedParams(params).num_envs, 1,
                                                    static_cast<uint64_t>(params.seed)},
                                params),
      params_(params) {
  // The rows show the pendulums' state (hanging at rest) until the first Reset, as before.
  for (int i = 0; i < num_envs(); ++i) WriteObservation(i);
}

PendulumVecEnv::PendulumVecEnv(int num_envs, int seed)
    : PendulumVecEnv(MakeParams(num_envs, seed)) {}

void PendulumVecEnv::Seed(int seed) {
  params_.seed = seed;
  for (int i = 0; i < num_envs(); ++i) {
    env(i).Seed(static_cast<uint64_t>(seed) + static_cast<uint64_t>(i));
  }
}

void PendulumVecEnv::SetState(int i, double theta, double theta_dot, int elapsed_steps) {
  PendulumState& s = env(i).mutable_state();
  s.theta = theta;
  s.theta_dot = theta_dot;
  s.elapsed_steps = elapsed_steps;
  WriteObservation(i);
}

}  // namespace airpilot::pendulum
