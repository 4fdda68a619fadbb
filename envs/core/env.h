// Env: one environment as the generic VecEnv drives it: Reset(obs) -> Step(action, obs) ->
// StepResult (reward, terminated apart from truncated) + info(), described by an EnvSpec (sizes,
// bounds, dtype, episode limit). A concept rather than a base class, so that the VecEnv's call
// per env and step is direct (and inlinable), never virtual.
#pragma once

#include <concepts>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <vector>

namespace airpilot::core {

// Element type of observations and actions. Only float32 exists (what PPO and SB3 use); it is
// named in the spec so that bindings can state it rather than assume it.
enum class Dtype { kFloat32 };

// What an env offers, as Gymnasium's observation_space / action_space and TimeLimit do.
struct EnvSpec {
  int observation_size = 0;
  int action_size = 0;
  Dtype dtype = Dtype::kFloat32;
  // Per-dimension bounds (Box spaces); +-infinity where a dimension is unbounded.
  std::vector<float> observation_low, observation_high;
  std::vector<float> action_low, action_high;
  int max_episode_steps = 0;  // agent steps after which an episode is truncated; 0 if none

  // A spec of the given sizes, every dimension unbounded.
  static EnvSpec Unbounded(int observation_size, int action_size, int max_episode_steps) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    EnvSpec s;
    s.observation_size = observation_size;
    s.action_size = action_size;
    s.observation_low.assign(observation_size, -kInf);
    s.observation_high.assign(observation_size, kInf);
    s.action_low.assign(action_size, -kInf);
    s.action_high.assign(action_size, kInf);
    s.max_episode_steps = max_episode_steps;
    return s;
  }
  // True when some action dimension has a finite bound: PPO clips its samples to the bounds
  // only then (an env with unbounded actions maps raw actions itself).
  bool HasActionBounds() const {
    for (int i = 0; i < action_size; ++i) {
      if (action_low[i] > -std::numeric_limits<float>::infinity() ||
          action_high[i] < std::numeric_limits<float>::infinity()) {
        return true;
      }
    }
    return false;
  }
};

struct StepResult {
  double reward = 0.0;
  bool terminated = false;  // a terminal state (crash, out of bounds): no bootstrap
  bool truncated = false;   // cut short (time limit, diverged physics): bootstrap from final obs
};

// What VecEnv<E> needs of E. An env is built as E(args..., seed); `Info` is what it reports
// besides the reward (an empty struct if nothing), read before an auto-reset clears it.
template <typename E>
concept Env = requires(E e, const E ce, const float* action, float* observation, std::ostream& out,
                       std::istream& in) {
  typename E::Info;
  { ce.spec() } -> std::convertible_to<const EnvSpec&>;
  e.Reset(observation);
  { e.Step(action, observation) } -> std::same_as<StepResult>;
  { ce.info() } -> std::convertible_to<const typename E::Info&>;
  ce.WriteState(out);
  e.ReadState(in);
};

// An env that can step several of its kind at once (E::kStepsTogether at most) computes exactly
// what their Step() calls would; VecEnv then steps its envs in fixed groups of up to that size
// (fewer where threads would otherwise wait: VecEnv::group_size()).
template <typename E>
concept StepsTogether = requires(E* const* envs, const float* const* actions,
                                 float* const* observations, StepResult* results) {
  { E::kStepsTogether } -> std::convertible_to<int>;
  E::StepTogether(envs, actions, observations, results, 1);
};

}  // namespace airpilot::core
