#include "agents/ppo/ppo_params.h"

#include <sstream>
#include <string>

namespace airpilot::agents {
namespace {}  // namespace

void PpoParams::Describe(ParamList& p) {
  p.Add("learning_rate", learning_rate, "", 0.0, 1.0,
        "Adam learning rate (constant); must be positive");
  p.Add("n_steps", n_steps, "steps", 1, 1 << 24, "steps per env in each rollout");
  p.Add("batch_size", batch_size, "samples", 1, 1 << 24,
        "minibatch size; at most n_steps * n_envs");
  p.Add("n_epochs", n_epochs, "", 1, 10000, "passes over each rollout");
  p.Add("gamma", gamma, "", 0.0, 1.0, "discount factor");
  p.Add("gae_lambda", gae_lambda, "", 0.0, 1.0, "GAE lambda (1 = Monte Carlo, 0 = TD(0))");
  p.Add("clip_range", clip_range, "", 0.0, 10.0,
        "PPO clip of the probability ratio to [1 - c, 1 + c]; must be positive");
  p.Add("ent_coef", ent_coef, "", 0.0, 10.0, "weight of the entropy bonus");
  p.Add("vf_coef", vf_coef, "", 0.0, 100.0, "weight of the value-function loss");
  p.Add("max_grad_norm", max_grad_norm, "", 0.0, 1e6,
        "global gradient 2-norm clip (torch clip_grad_norm_); must be positive");
  p.Add("normalize_advantage", normalize_advantage,
        "normalise advantages to zero mean and unit std within each minibatch");
  p.Add("hidden_size", hidden_size, "units", 1, 4096, "units in each hidden layer");
  p.Add("hidden_layers", hidden_layers, "", 0, 16, "number of tanh hidden layers");
  p.Add("shared_trunk", shared_trunk,
        "one trunk with separate policy and value heads (the paper); false = separate policy "
        "and value networks (SB3's default)");
  p.Add("log_std_init", log_std_init, "", -20.0, 5.0,
        "initial log standard deviation of the state-independent Gaussian");
  p.Add("initial_action", initial_action, "", -1e3, 1e3,
        "initial mean action (the action head's bias; first min(3, action size) components): "
        "in the gains mode [-1, 1] per gain, 0 = mid-range gains");
  p.Add("normalize_observations", normalize_observations,
        "normalise observations by their running mean and variance (SB3 VecNormalize, clip 10, "
        "eps 1e-8); the statistics are saved with the policy");
  p.Add("adam_eps", adam_eps, "", 0.0, 1.0,
        "Adam eps added to sqrt(v_hat) (SB3's PPO policy: 1e-5; torch default 1e-8)");
  p.Add("seed", seed, "", 0, 2147483647, "seed of the weights, action noise and shuffles");
}

std::vector<ParamError> PpoParams::Validate(int n_envs) const {
  std::vector<ParamError> errors;
  // Ranges from the one list Describe() writes.
  errors = RangeErrorsOf(*this);
  // Zero is inside the ranges above (they are closed) but makes no sense for these three.
  if (learning_rate == 0.0) errors.push_back({"learning_rate", "must be positive"});
  if (clip_range == 0.0) errors.push_back({"clip_range", "must be positive"});
  if (max_grad_norm == 0.0) errors.push_back({"max_grad_norm", "must be positive"});
  // One sample has no standard deviation (SB3 asserts the same).
  if (normalize_advantage && batch_size == 1) {
    errors.push_back({"batch_size",
                      "must be greater than 1 when normalize_advantage is on",
                      {"normalize_advantage"}});
  }
  if (n_envs < 1) {
    errors.push_back({"n_envs", "must be at least 1"});
    return errors;
  }
  const long long samples = static_cast<long long>(n_steps) * n_envs;
  if (batch_size > samples) {
    std::ostringstream s;
    s << "batch_size " << batch_size << " exceeds the rollout size n_steps * n_envs = " << samples;
    errors.push_back({"batch_size", s.str(), {"n_steps", "vec_env.num_envs", "pendulum.num_envs"}});
  }
  if (samples > (1LL << 30)) {
    errors.push_back({"n_steps",
                      "n_steps * n_envs must be at most 2^30 samples",
                      {"vec_env.num_envs", "pendulum.num_envs"}});
  }
  return errors;
}

}  // namespace airpilot::agents
