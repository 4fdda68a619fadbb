#include "experiments/results/record_fields.h"

// Accessors are captureless lambdas, so each row of a table stays one short entry. A field's JSON
// key is its member's name unless given (AIRPILOT_FIELD_AS); a vector's components are columns
// member_x/_y/_z in HDF5 and one array `member` in JSON.
#define AIRPILOT_FIELD_AS(T, member, json, units, precision, doc)                         \
  Field<T> {                                                                              \
#member, units, doc, [](const T& r) { return static_cast<double>(r.member); },          \
        [](T& r, double v) { r.member = static_cast<decltype(r.member)>(v); },              \
        KindOf<decltype(T::member)>(), json, precision \
  }
#define AIRPILOT_FIELD(T, member, units, precision, doc) \
  AIRPILOT_FIELD_AS(T, member, #member, units, precision, doc)
#define AIRPILOT_VECTOR_FIELD(T, member, axis, i, units, precision, doc)                           \
  Field<T> {                                                                                       \
#member "_" axis, units, doc,                                                                  \
        [](const T& r) { return r.member[i]; }, [](T & r,                                          \
                                                   double v) { r.member[i] = v; },                 \
                                                                                FieldKind::kReal,  \
                                                                                #member, precision \
  }

namespace airpilot {

const std::vector<Field<LegMetrics>>& LegFields() {
  using L = LegMetrics;
  static const std::vector<Field<L>> fields = {
      AIRPILOT_FIELD_AS(L, leg_index, "leg", "", -1, "leg of its episode, 0 first"),
      AIRPILOT_VECTOR_FIELD(L, start, "x", 0, "m", -1,
                            "start of the leg (ENU): the position when the target was given"),
      AIRPILOT_VECTOR_FIELD(L, start, "y", 1, "m", -1,
                            "start of the leg (ENU): the position when the target was given"),
      AIRPILOT_VECTOR_FIELD(L, start, "z", 2, "m", -1,
                            "start of the leg (ENU): the position when the target was given"),
      AIRPILOT_VECTOR_FIELD(L, target, "x", 0, "m", 2, "target of the leg (ENU)"),
      AIRPILOT_VECTOR_FIELD(L, target, "y", 1, "m", 2, "target of the leg (ENU)"),
      AIRPILOT_VECTOR_FIELD(L, target, "z", 2, "m", 2, "target of the leg (ENU)"),
      AIRPILOT_FIELD(L, distance_m, "m", -1, "Eq. 8: |target - start|"),
      AIRPILOT_FIELD(L, settled, "", 0,
                     "1 (true) if the drone stayed within task.tolerance (0.1 m) of the target for "
                     "task.settle_steps (50) consecutive agent steps"),
      AIRPILOT_FIELD(L, settling_time_s, "s", 3,
                     "time from the leg's start to the final entry into the tolerance: "
                     "dt (n - 50), n the agent step at which it settled (the paper's "
                     "0.04 (Timestep - 50)); infinite (JSON null) when the leg did not settle"),
      AIRPILOT_FIELD(L, effective_speed_mps, "m/s", 3,
                     "Eq. 9: distance_m / settling_time_s; 0 when the leg did not settle, as "
                     "the paper plots it (Fig. 14)"),
      AIRPILOT_FIELD(L, nav_error_m, "m", 3,
                     "navigation error: mean distance to the target over the leg's last "
                     "task.settle_steps agent steps (2 s); for a settled leg its settling "
                     "window, for one cut off by the episode's end (the paper's PID, 1.36 m) "
                     "the last 2 s; NaN (JSON null) for a diverged leg, never 0"),
      AIRPILOT_FIELD(L, final_error_m, "m", -1,
                     "distance to the target at the leg's end; NaN (JSON null) for a diverged leg"),
      AIRPILOT_FIELD(L, overshoot_m, "m", 3,
                     "the furthest the drone went past the target along the start-to-target "
                     "line: max over the leg of (p - target) . u, u the unit start-to-target "
                     "vector, and 0 if never positive"),
      AIRPILOT_FIELD(L, passed_target, "", -1,
                     "1 (true) if the drone went past the target along the start-to-target line at "
                     "least once (the paper calls the overshoot undefined otherwise, Fig. 16; we "
                     "report 0 and this flag)"),
      AIRPILOT_FIELD(L, energy_j, "J", 1,
                     "rotor shaft work: sum over physics steps and rotors of moment_constant "
                     "x thrust x |w| x dt (the drag torque times the rotor speed)"),
      AIRPILOT_FIELD(L, max_tilt_deg, "deg", 1,
                     "the largest angle between body z and world z during the leg"),
      AIRPILOT_FIELD(L, duration_s, "s", -1, "agent steps of the leg x dt"),
      AIRPILOT_FIELD(L, crashed, "", 0,
                     "1 (true) if the episode ended on this leg by a contact of the drone with the "
                     "world, or a tilt past task.crash_tilt"),
      AIRPILOT_FIELD(
          L, diverged, "", 0,
          "1 (true) if the physics diverged on this leg (a non-finite state, a velocity "
          "past 1000 m/s or rad/s, a MuJoCo warning): the episode is truncated there, the "
          "diverging step counts in duration_s and adds nothing else"),
      AIRPILOT_FIELD(L, invalid_actions, "", 0,
                     "agent steps of the leg whose action had a non-finite component; each is "
                     "replaced and the flight goes on: a gain by its mid-range, a velocity by 0, "
                     "a position by the measured one"),
  };
  return fields;
}

const std::vector<Field<EvaluationSummary>>& SummaryFields() {
  using S = EvaluationSummary;
  static const std::vector<Field<S>> fields = {
      AIRPILOT_FIELD(S, legs, "", 0, "legs evaluated"),
      AIRPILOT_FIELD(S, success_rate, "", 3, "share of legs that settled"),
      AIRPILOT_FIELD(S, nav_error_m, "m", 3,
                     "mean over the legs that did not diverge (diverged_rate counts the others); "
                     "NaN (JSON null) if every leg diverged"),
      AIRPILOT_FIELD(S, effective_speed_mps, "m/s", 3, "mean over legs, 0 for unsettled ones"),
      AIRPILOT_FIELD(S, settling_time_s, "s", 3, "mean over settled legs; inf if none settled"),
      AIRPILOT_FIELD(S, overshoot_m, "m", 3, "mean over legs"),
      AIRPILOT_FIELD(S, energy_j, "J", 1, "mean over legs"),
      AIRPILOT_FIELD(S, max_tilt_deg, "deg", 1, "mean over legs of each leg's largest tilt"),
      AIRPILOT_FIELD(S, crash_rate, "", 3, "share of legs that crashed"),
      AIRPILOT_FIELD(S, diverged_rate, "", 3, "share of legs whose physics diverged"),
      AIRPILOT_FIELD(S, invalid_action_rate, "", 3,
                     "share of legs with at least one non-finite action"),
      AIRPILOT_FIELD(S, mean_return, "", 1, "mean episode return under the run's reward"),
  };
  return fields;
}

const std::vector<Field<agents::PpoStats>>& UpdateFields() {
  using P = agents::PpoStats;
  static const std::vector<Field<P>> fields = {
      AIRPILOT_FIELD(P, timesteps, "steps", -1, "env steps so far, all envs"),
      AIRPILOT_FIELD(P, iterations, "", -1, "rollouts and updates so far"),
      AIRPILOT_FIELD(P, episodes, "", -1, "episodes finished so far"),
      AIRPILOT_FIELD(P, mean_episode_return, "", -1, "over the last 100 episodes; NaN before one"),
      AIRPILOT_FIELD(P, mean_episode_length, "steps", -1, "over the last 100 episodes"),
      AIRPILOT_FIELD(P, policy_loss, "", -1, "mean over the update's minibatches"),
      AIRPILOT_FIELD(P, value_loss, "", -1, "mean over the update's minibatches"),
      AIRPILOT_FIELD(P, entropy_loss, "", -1, "-entropy, mean over minibatches"),
      AIRPILOT_FIELD(P, entropy, "", -1, "of the policy after the update, per sample"),
      AIRPILOT_FIELD(P, loss, "", -1, "of the last minibatch"),
      AIRPILOT_FIELD(P, approx_kl, "", -1, "over the last epoch"),
      AIRPILOT_FIELD(P, clip_fraction, "", -1, "share of clipped ratios"),
      AIRPILOT_FIELD(P, explained_variance, "", -1, "of the rollout's values for its returns"),
      AIRPILOT_FIELD(P, std, "", -1, "mean action standard deviation after the update"),
      AIRPILOT_FIELD(P, grad_norm, "", -1, "mean gradient norm before clipping"),
  };
  return fields;
}

const std::vector<Field<EpisodeRecord>>& EpisodeFields() {
  using E = EpisodeRecord;
  static const std::vector<Field<E>> fields = {
      AIRPILOT_FIELD(E, timestep, "steps", -1, "env steps of the run when the episode ended"),
      AIRPILOT_FIELD(E, env, "", -1, "index of the env in the VecEnv"),
      AIRPILOT_FIELD(E, episode_return, "", -1, "return under the run's reward"),
      AIRPILOT_FIELD(E, length, "steps", -1, "agent steps"),
  };
  return fields;
}

}  // namespace airpilot
