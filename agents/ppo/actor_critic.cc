#include "agents/ppo/actor_critic.h"

#include <algorithm>
#include <stdexcept>

#include "agents/nn/orthogonal_init.h"

namespace airpilot::agents {

ActorCriticLayout MakeActorCriticLayout(const ActorCriticShape& shape) {
  if (shape.observation_size < 1 || shape.action_size < 1 || shape.hidden_size < 1 ||
      shape.hidden_layers < 0) {
    throw std::logic_error("MakeActorCriticLayout: sizes must be positive");
  }
  ActorCriticLayout layout;
  layout.shape = shape;
  const std::vector<int> hidden(shape.hidden_layers, shape.hidden_size);
  const int policy_outputs = shape.action_size + (shape.shared_trunk ? 1 : 0);
  layout.policy = nn::MakeMlpLayout(shape.observation_size, hidden, policy_outputs, 0);
  int offset = layout.policy.parameter_count;
  if (!shape.shared_trunk) {
    layout.value = nn::MakeMlpLayout(shape.observation_size, hidden, 1, offset);
    offset += layout.value.parameter_count;
  } else {
    layout.value.input_size = shape.observation_size;
    layout.value.parameter_offset = offset;
  }
  layout.log_std_offset = offset;
  layout.parameter_count = offset + shape.action_size;
  return layout;
}

void InitActorCritic(const ActorCriticLayout& layout, double log_std_init,
                     const std::array<double, 3>& initial_action, Rng& rng, float* parameters) {
  const double hidden_gain = std::sqrt(2.0);
  const int a = layout.shape.action_size;
  if (layout.shape.shared_trunk) {
    // The combined head is SB3's action_net (a rows, gain 0.01) stacked on its value_net (one
    // row, gain 1), each initialised as its own orthogonal matrix.
    const auto& layers = layout.policy.layers;
    for (size_t l = 0; l + 1 < layers.size(); ++l) {
      nn::InitDenseLayer(layers[l], hidden_gain, rng, parameters);
    }
    const nn::DenseLayer& head = layers.back();
    nn::OrthogonalFill(a, head.inputs, 0.01, rng, parameters + head.weight_offset);
    nn::OrthogonalFill(1, head.inputs, 1.0, rng, parameters + head.weight_offset + a * head.inputs);
    std::fill_n(parameters + head.bias_offset, head.outputs, 0.0f);
  } else {
    nn::InitMlp(layout.policy, hidden_gain, 0.01, rng, parameters);
    nn::InitMlp(layout.value, hidden_gain, 1.0, rng, parameters);
  }
  // The action mean's bias: the policy head's first a outputs in both layouts.
  const int action_bias = layout.policy.layers.back().bias_offset;
  for (int i = 0; i < std::min(a, 3); ++i) {
    parameters[action_bias + i] = static_cast<float>(initial_action[i]);
  }
  std::fill_n(parameters + layout.log_std_offset, a, static_cast<float>(log_std_init));
}

template <typename T>
ActorCriticWorkspace<T> MakeActorCriticWorkspace(const ActorCriticLayout& layout, int capacity) {
  ActorCriticWorkspace<T> ws;
  ws.policy = nn::MakeMlpWorkspace<T>(layout.policy, capacity);
  ws.policy_output_gradient = nn::Batch<T>::Zero(capacity, layout.policy.output_size);
  if (!layout.shape.shared_trunk) {
    ws.value = nn::MakeMlpWorkspace<T>(layout.value, capacity);
    ws.value_output_gradient = nn::Batch<T>::Zero(capacity, 1);
  }
  return ws;
}

template <typename T>
void ActorCriticForward(const ActorCriticLayout& layout, const T* parameters,
                        const nn::ConstBatchRef<T>& observations, ActorCriticWorkspace<T>& ws) {
  nn::MlpForward(layout.policy, parameters, observations, ws.policy);
  if (!layout.shape.shared_trunk) nn::MlpForward(layout.value, parameters, observations, ws.value);
}

template <typename T>
void ActorCriticBackward(const ActorCriticLayout& layout, const T* parameters,
                         const nn::ConstBatchRef<T>& observations, ActorCriticWorkspace<T>& ws,
                         T* gradients) {
  const int n = static_cast<int>(observations.rows());
  nn::MlpBackward<T>(layout.policy, parameters, observations, ws.policy_output_gradient.topRows(n),
                     ws.policy, gradients);
  if (!layout.shape.shared_trunk) {
    nn::MlpBackward<T>(layout.value, parameters, observations, ws.value_output_gradient.topRows(n),
                       ws.value, gradients);
  }
}

template ActorCriticWorkspace<float> MakeActorCriticWorkspace<float>(const ActorCriticLayout&, int);
template ActorCriticWorkspace<double> MakeActorCriticWorkspace<double>(const ActorCriticLayout&,
                                                                       int);
template void ActorCriticForward<float>(const ActorCriticLayout&, const float*,
                                        const nn::ConstBatchRef<float>&,
                                        ActorCriticWorkspace<float>&);
template void ActorCriticForward<double>(const ActorCriticLayout&, const double*,
                                         const nn::ConstBatchRef<double>&,
                                         ActorCriticWorkspace<double>&);
template void ActorCriticBackward<float>(const ActorCriticLayout&, const float*,
                                         const nn::ConstBatchRef<float>&,
                                         ActorCriticWorkspace<float>&, float*);
template void ActorCriticBackward<double>(const ActorCriticLayout&, const double*,
                                          const nn::ConstBatchRef<double>&,
                                          ActorCriticWorkspace<double>&, double*);

}  // namespace airpilot::agents
