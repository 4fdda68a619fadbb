// RolloutBuffer: n_steps x n_envs transitions (row step * n_envs + env) -> ComputeGae ->
// advantages and returns. Truncated episodes are bootstrapped when the step is recorded (the
// reward gets gamma V(final observation) added, as SB3 >= 2 does); terminated ones are not.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "envs/core/vector_env.h"

namespace airpilot::agents {

using core::BatchMatrix;

struct RolloutBuffer {
  int n_steps = 0;
  int n_envs = 0;
  BatchMatrix observations;    // (n_steps n_envs) x obs, as the policy saw them (normalised)
  BatchMatrix actions;         // the unclipped Gaussian samples
  Eigen::VectorXf rewards;     // with the truncation bootstrap added
  Eigen::VectorXf values;      // V(observation)
  Eigen::VectorXf log_probs;   // log pi(action | observation) at collection time
  std::vector<uint8_t> dones;  // the episode ended at this step (terminated or truncated)
  Eigen::VectorXf advantages;  // filled by ComputeGae
  Eigen::VectorXf returns;     // advantages + values

  int size() const { return n_steps * n_envs; }
};

RolloutBuffer MakeRolloutBuffer(int n_steps, int n_envs, int observation_size, int action_size);

// The reward to store for one env's step: a truncated (and not terminated) episode gets
// gamma * V(final observation) added, because its return would have continued.
inline float BootstrappedReward(float reward, bool terminated, bool truncated, float final_value,
                                float gamma) {
  return truncated && !terminated ? reward + gamma * final_value : reward;
}

// GAE(gamma, lambda) backwards over the buffer: delta_t = r_t + gamma V_{t+1} (1 - done_t) - V_t,
// A_t = delta_t + gamma lambda (1 - done_t) A_{t+1}; last_values are V of the observations after
// the last step. A done step cuts both the bootstrap and the advantage trace.
void ComputeGae(const Eigen::VectorXf& last_values, float gamma, float gae_lambda,
                RolloutBuffer& buffer);

// 1 - Var(returns - values) / Var(returns) over the buffer (NaN when returns are constant), as
// SB3's explained_variance.
double ExplainedVariance(const RolloutBuffer& buffer);

}  // namespace airpilot::agents
