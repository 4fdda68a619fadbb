// ActorCritic: observations (n x obs, row-major) -> MLP(s) -> action means (n x act) and values
// (n); the policy is a diagonal Gaussian around the means with a state-independent log-std that
// is one more slice of the flat parameter vector. With a shared trunk one net outputs
// [means..., value]; otherwise a policy net and a value net of the same hidden shape.
#pragma once

#include <array>
#include <cmath>

#include "agents/nn/mlp.h"
#include "common/rng.h"

namespace airpilot::agents {

struct ActorCriticShape {
  int observation_size = 0;
  int action_size = 0;
  int hidden_size = 64;
  int hidden_layers = 2;
  bool shared_trunk = true;

  bool operator==(const ActorCriticShape&) const = default;
};

// Where everything sits in the flat parameter vector: the policy net (or the shared net), then
// the value net (separate networks only), then log_std (action_size floats).
struct ActorCriticLayout {
  ActorCriticShape shape;
  nn::MlpLayout policy;  // shared trunk: outputs [mean_0 .. mean_{A-1}, value]; else the means
  nn::MlpLayout value;   // separate value net; no layers with a shared trunk
  int log_std_offset = 0;
  int parameter_count = 0;
};

ActorCriticLayout MakeActorCriticLayout(const ActorCriticShape& shape);

// SB3's init: orthogonal weights with gain sqrt(2) in hidden layers, 0.01 on the policy output,
// 1 on the value output; zero biases except the action mean's, which starts at initial_action
// (its first min(3, action size) components; the rest 0), so that the first policy acts near it
// whatever its input; log_std = log_std_init.
void InitActorCritic(const ActorCriticLayout& layout, double log_std_init,
                     const std::array<double, 3>& initial_action, Rng& rng, float* parameters);

template <typename T>
struct ActorCriticWorkspace {
  nn::MlpWorkspace<T> policy;
  nn::MlpWorkspace<T> value;  // separate value net only
  // dLoss/dOutput of each net, filled by the loss before ActorCriticBackward.
  nn::Batch<T> policy_output_gradient;
  nn::Batch<T> value_output_gradient;
};

template <typename T>
ActorCriticWorkspace<T> MakeActorCriticWorkspace(const ActorCriticLayout& layout, int capacity);

template <typename T>
void ActorCriticForward(const ActorCriticLayout& layout, const T* parameters,
                        const nn::ConstBatchRef<T>& observations, ActorCriticWorkspace<T>& ws);

// Backward after ActorCriticForward on the same observations, from the top n rows of
// ws.policy_output_gradient (and ws.value_output_gradient for separate nets). Writes the nets'
// gradient slices; leaves the log_std slice to the caller.
template <typename T>
void ActorCriticBackward(const ActorCriticLayout& layout, const T* parameters,
                         const nn::ConstBatchRef<T>& observations, ActorCriticWorkspace<T>& ws,
                         T* gradients);

// Views of the last forward's n results.
template <typename T>
auto ActionMeans(const ActorCriticLayout& layout, const ActorCriticWorkspace<T>& ws, int n) {
  return nn::MlpOutput(ws.policy, n).leftCols(layout.shape.action_size);
}
template <typename T>
auto Values(const ActorCriticLayout& layout, const ActorCriticWorkspace<T>& ws, int n) {
  return layout.shape.shared_trunk ? nn::MlpOutput(ws.policy, n).col(layout.shape.action_size)
                                   : nn::MlpOutput(ws.value, n).col(0);
}

// log(sqrt(2 pi)), the normalising constant of each Gaussian dimension.
inline constexpr double kLogSqrt2Pi = 0.91893853320467274178;

// The diagonal Gaussian's per-dimension constants, computed once per set of parameters:
// 1 / sigma_j^2 = exp(-2 log_std_j) and the log normaliser -sum_j (log_std_j + log(sqrt(2 pi))).
template <typename T>
T GaussianInverseVariance(T log_std) {
  return std::exp(T(-2) * log_std);
}
template <typename T>
T GaussianLogNormalizer(const T* log_std, int n) {
  T sum = 0;
  for (int j = 0; j < n; ++j) sum += log_std[j];
  return -sum - T(n) * T(kLogSqrt2Pi);
}

// log N(action; mean, diag(sigma^2)) summed over the n dimensions, from the constants above.
// The rollout and the loss both call this, so that the first epoch's ratios are exactly 1
// wherever the means agree.
template <typename T>
T DiagGaussianLogProb(const T* action, const T* mean, const T* inverse_variance, T log_normalizer,
                      int n) {
  T quad = 0;
  for (int j = 0; j < n; ++j) {
    const T d = action[j] - mean[j];
    quad += d * d * inverse_variance[j];
  }
  return T(-0.5) * quad + log_normalizer;
}

// The same from log_std directly, as torch.distributions.Normal(mean, exp(log_std))
// .log_prob(action).sum(-1); for tests and one-off use (it recomputes the constants).
template <typename T>
T DiagGaussianLogProb(const T* action, const T* mean, const T* log_std, int n) {
  T quad = 0;
  for (int j = 0; j < n; ++j) {
    const T d = action[j] - mean[j];
    quad += d * d * GaussianInverseVariance(log_std[j]);
  }
  return T(-0.5) * quad + GaussianLogNormalizer(log_std, n);
}

// Entropy of the diagonal Gaussian: sum of 0.5 + log(sqrt(2 pi)) + log_std.
template <typename T>
T DiagGaussianEntropy(const T* log_std, int n) {
  T sum = 0;
  for (int j = 0; j < n; ++j) sum += T(0.5) + T(kLogSqrt2Pi) + log_std[j];
  return sum;
}

}  // namespace airpilot::agents
