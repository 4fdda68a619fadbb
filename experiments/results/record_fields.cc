#include "experiments/results/record_fields.h"

// Accessors are captureless lambdas, so each row of a table stays one line.
#define AIRPILOT_FIELD(T, member, units, doc)                                    \
  Field<T> {                                                                     \
#member, units, doc, [](const T& r) { return static_cast<double>(r.member); }, \
        [](T& r, double v) { r.member = static_cast<decltype(r.member)>(v); } \
  }
#define AIRPILOT_VECTOR_FIELD(T, member, axis, i, units, doc)                            \
  Field<T> {                                                                             \
#member "_" axis, units, doc,                                                        \
        [](const T& r) { return r.member[i]; }, [](T & r, double v) { r.member[i] = v; } \
  }

namespace airpilot {

const std::vector<Field<LegMetrics>>& LegFields() {
  using L = LegMetrics;
  static const std::vector<Field<L>> fields = {
      AIRPILOT_FIELD(L, leg_index, "", "leg of its episode, 0 first"),
      AIRPILOT_VECTOR_FIELD(L, start, "x", 0, "m", "start of the leg, ENU"),
      AIRPILOT_VECTOR_FIELD(L, start, "y", 1, "m", "start of the leg, ENU"),
      AIRPILOT_VECTOR_FIELD(L, start, "z", 2, "m", "start of the leg, ENU"),
      AIRPILOT_VECTOR_FIELD(L, target, "x", 0, "m", "target of the leg, ENU"),
      AIRPILOT_VECTOR_FIELD(L, target, "y", 1, "m", "target of the leg, ENU"),
      AIRPILOT_VECTOR_FIELD(L, target, "z", 2, "m", "target of the leg, ENU"),
      AIRPILOT_FIELD(L, distance_m, "m", "start to target (Eq. 8)"),
      AIRPILOT_FIELD(L, settled, "", "1 if the leg settled"),
      AIRPILOT_FIELD(L, settling_time_s, "s", "final entry into tolerance; inf if unsettled"),
      AIRPILOT_FIELD(L, effective_speed_mps, "m/s", "Eq. 9; 0 when not settled"),
      AIRPILOT_FIELD(L, nav_error_m, "m", "mean distance over the settling window"),
      AIRPILOT_FIELD(L, final_error_m, "m", "distance at the leg's end"),
      AIRPILOT_FIELD(L, overshoot_m, "m", "furthest past the target along start->target"),
      AIRPILOT_FIELD(L, passed_target, "", "1 if the drone crossed the target plane"),
      AIRPILOT_FIELD(L, energy_j, "J", "rotor shaft work over the leg"),
      AIRPILOT_FIELD(L, max_tilt_deg, "deg", "largest tilt over the leg"),
      AIRPILOT_FIELD(L, duration_s, "s", "length of the leg"),
      AIRPILOT_FIELD(L, crashed, "", "1 if the leg ended in a crash"),
  };
  return fields;
}

const std::vector<Field<EvaluationSummary>>& SummaryFields() {
  using S = EvaluationSummary;
  static const std::vector<Field<S>> fields = {
      AIRPILOT_FIELD(S, legs, "", "legs evaluated"),
      AIRPILOT_FIELD(S, success_rate, "", "share of legs that settled"),
      AIRPILOT_FIELD(S, nav_error_m, "m", "mean over legs"),
      AIRPILOT_FIELD(S, effective_speed_mps, "m/s", "mean over legs, 0 for unsettled ones"),
      AIRPILOT_FIELD(S, settling_time_s, "s", "mean over settled legs; inf if none settled"),
      AIRPILOT_FIELD(S, overshoot_m, "m", "mean over legs"),
      AIRPILOT_FIELD(S, energy_j, "J", "mean over legs"),
      AIRPILOT_FIELD(S, max_tilt_deg, "deg", "mean over legs of each leg's largest tilt"),
      AIRPILOT_FIELD(S, crash_rate, "", "share of legs that crashed"),
      AIRPILOT_FIELD(S, mean_return, "", "mean episode return under the run's reward"),
  };
  return fields;
}

const std::vector<Field<agents::PpoStats>>& UpdateFields() {
  using P = agents::PpoStats;
  static const std::vector<Field<P>> fields = {
      AIRPILOT_FIELD(P, timesteps, "steps", "env steps so far, all envs"),
      AIRPILOT_FIELD(P, iterations, "", "rollouts and updates so far"),
      AIRPILOT_FIELD(P, episodes, "", "episodes finished so far"),
      AIRPILOT_FIELD(P, mean_episode_return, "", "over the last 100 episodes; NaN before one"),
      AIRPILOT_FIELD(P, mean_episode_length, "steps", "over the last 100 episodes"),
      AIRPILOT_FIELD(P, policy_loss, "", "mean over the update's minibatches"),
      AIRPILOT_FIELD(P, value_loss, "", "mean over the update's minibatches"),
      AIRPILOT_FIELD(P, entropy_loss, "", "-entropy, mean over minibatches"),
      AIRPILOT_FIELD(P, entropy, "", "of the policy after the update, per sample"),
      AIRPILOT_FIELD(P, loss, "", "of the last minibatch"),
      AIRPILOT_FIELD(P, approx_kl, "", "over the last epoch"),
      AIRPILOT_FIELD(P, clip_fraction, "", "share of clipped ratios"),
      AIRPILOT_FIELD(P, explained_variance, "", "of the rollout's values for its returns"),
      AIRPILOT_FIELD(P, std, "", "mean action standard deviation after the update"),
      AIRPILOT_FIELD(P, grad_norm, "", "mean gradient norm before clipping"),
  };
  return fields;
}

const std::vector<Field<EpisodeRecord>>& EpisodeFields() {
  using E = EpisodeRecord;
  static const std::vector<Field<E>> fields = {
      AIRPILOT_FIELD(E, timestep, "steps", "env steps of the run when the episode ended"),
      AIRPILOT_FIELD(E, env, "", "index of the env in the VecEnv"),
      AIRPILOT_FIELD(E, episode_return, "", "return under the run's reward"),
      AIRPILOT_FIELD(E, length, "steps", "agent steps"),
  };
  return fields;
}

}  // namespace airpilot
