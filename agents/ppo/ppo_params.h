// PpoParams: the PPO hyperparameters (Stable-Baselines3's names and defaults, plus the network
// shape) -> Describe()/Validate() -> PpoTrainer. Data only; the trainer holds the operations.
#pragma once

#include <vector>

#include "common/params.h"

namespace airpilot::agents {

struct PpoParams {
  double learning_rate = 3e-4;      // Adam step size, constant
  int n_steps = 2048;               // steps per env per rollout
  int batch_size = 64;              // minibatch size
  int n_epochs = 10;                // passes over each rollout
  double gamma = 0.99;              // discount
  double gae_lambda = 0.95;         // GAE bias/variance trade-off
  double clip_range = 0.2;          // PPO ratio clip
  double ent_coef = 0.0;            // entropy bonus weight
  double vf_coef = 0.5;             // value loss weight
  double max_grad_norm = 0.5;       // global gradient-norm clip
  bool normalize_advantage = true;  // per minibatch
  int hidden_size = 64;             // units per hidden layer
  int hidden_layers = 2;            // tanh hidden layers
  // The paper's shared trunk with separate policy and value heads; false = separate policy and
  // value networks of the same shape (SB3's default).
  bool shared_trunk = true;
  double log_std_init = 0.0;  // initial log standard deviation of the Gaussian policy
  // Initial mean action (the action head's bias), in the env's raw action units: in the gains mode
  // -1..1 maps onto each gain's range, so 0 starts at mid-range gains and (-1, -1, 1) at the
  // slowest law (Kp min, Ki min, Kd max), a policy that fails to settle as the paper's first did.
  Vec3Param initial_action = {0.0, 0.0, 0.0};
  // Running mean/variance of observations as SB3's VecNormalize (clip 10, eps 1e-8), updated
  // during rollouts and saved with the policy.
  bool normalize_observations = false;
  // Adam's eps: SB3's ActorCriticPolicy passes 1e-5 to torch.optim.Adam (whose default is 1e-8).
  double adam_eps = 1e-5;
  int seed = 0;  // weights, action noise and minibatch shuffles

  void Describe(ParamList& p);
  // Ranges of every field (walks Describe, so both agree) plus the checks that need the number
  // of envs: n_envs >= 1, batch_size <= n_steps * n_envs, more than one sample per rollout when
  // advantages are normalised.
  std::vector<ParamError> Validate(int n_envs = 1) const;
};

}  // namespace airpilot::agents
