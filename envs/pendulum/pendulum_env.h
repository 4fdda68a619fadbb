// Pendulum: a torque -> one Gymnasium Pendulum-v1 swing-up pendulum (semi-implicit Euler, dt
// 0.05 s) -> observation [cos th, sin th, th_dot], reward, truncation after max_episode_steps
// (never terminated). A single env; core::VecEnv batches, seeds (seed + i) and auto-resets it.
// Units: th in rad (0 = upright, counter-clockwise positive), th_dot in rad/s, torque in N m.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "common/errors.h"
#include "common/params.h"
#include "common/rng.h"
#include "envs/core/env.h"
#include "envs/core/vec_env.h"

namespace airpilot::pendulum {

using core::BatchMatrix;

// Gymnasium's constants (gymnasium/envs/classic_control/pendulum.py).
inline constexpr double kMaxSpeed = 8.0;   // rad/s, |th_dot| clip
inline constexpr double kMaxTorque = 2.0;  // N m, |u| clip and the action bounds
inline constexpr double kDt = 0.05;        // s
inline constexpr double kMass = 1.0;       // kg
inline constexpr double kLength = 1.0;     // m
inline constexpr int kObservationSize = 3;
inline constexpr int kActionSize = 1;

struct PendulumParams {
  int num_envs = 1;
  int seed = 0;                 // env i is seeded seed + i
  double g = 10.0;              // m/s^2, Gymnasium's default (not 9.81)
  int max_episode_steps = 200;  // TimeLimit of Pendulum-v1

  void Describe(ParamList& p);
  std::vector<ParamError> Validate() const;
};

// One pendulum's whole state: data, stepped by the functions below.
struct PendulumState {
  double theta = 0.0;      // rad
  double theta_dot = 0.0;  // rad/s
  int elapsed_steps = 0;   // since the last reset
  Rng rng;                 // the reset distribution's draws
};

// Gymnasium's angle_normalize: ((x + pi) mod 2 pi) - pi with Python's floor modulo, in [-pi, pi).
double AngleNormalize(double x);

// One step of Gymnasium's PendulumEnv.step: u clipped to +-kMaxTorque, reward
// -(angle_normalize(th)^2 + 0.1 th_dot^2 + 0.001 u^2) of the state before the step,
// th_dot' = clip(th_dot + (3 g / (2 l) sin th + 3 / (m l^2) u) dt, +-kMaxSpeed),
// th' = th + th_dot' dt. Returns the reward; counts the step.
double StepPendulum(double g, double torque, PendulumState& s);

// th ~ U[-pi, pi), th_dot ~ U[-1, 1), drawn in that order from s.rng; clears the step count.
void ResetPendulum(PendulumState& s);

// [cos th, sin th, th_dot] as float.
void PendulumObservation(const PendulumState& s, float* observation);

// PendulumEnv: one torque (N m) -> one Pendulum-v1 step -> [cos th, sin th, th_dot], reward,
// truncated after max_episode_steps (never terminated). Batched by core::VecEnv.
class PendulumEnv {
 public:
  struct Info {};  // the pendulum reports nothing besides its reward

  // `params` must have passed PendulumParams::Validate (PendulumVecEnv checks it).
  PendulumEnv(const PendulumParams& params, uint64_t seed);

  const core::EnvSpec& spec() const { return spec_; }
  // Re-seeds the reset distribution's stream (the next Reset draws from it).
  void Seed(uint64_t seed) { state_.rng.Seed(seed); }
  void Reset(float* observation);  // draws a new start
  core::StepResult Step(const float* action, float* observation);
  const Info& info() const { return info_; }
  void WriteObservation(float* observation) const { PendulumObservation(state_, observation); }

  const PendulumState& state() const { return state_; }
  PendulumState& mutable_state() { return state_; }

  // The pendulum's state and its Rng; ReadState throws std::runtime_error on a truncated stream.
  void WriteState(std::ostream& out) const;
  void ReadState(std::istream& in);

 private:
  double g_;
  core::EnvSpec spec_;
  PendulumState state_;
  Info info_;
};

// PendulumVecEnv: N pendulums on the generic VecEnv (env i seeded seed + i), with the
// pendulum's parameters and a few accessors for tests and replays.
class PendulumVecEnv : public core::VecEnv<PendulumEnv> {
 public:
  // Throws BadInputError listing the PendulumParams::Validate errors.
  explicit PendulumVecEnv(const PendulumParams& params);
  PendulumVecEnv(int num_envs, int seed);

  // Re-seeds env i with seed + i (the next Reset draws from the fresh streams).
  void Seed(int seed);
  const PendulumParams& params() const { return params_; }
  const PendulumState& state(int i) const { return env(i).state(); }
  // Puts env i into a given state (tests, replays) and refreshes its observation row.
  void SetState(int i, double theta, double theta_dot, int elapsed_steps = 0);

 private:
  PendulumParams params_;
};

}  // namespace airpilot::pendulum
