// Evaluation: config + a controller + K seeded targets -> K one-leg episodes from the start ->
// each leg's metrics and their summary (docs/metrics.md). The same set of targets for every
// controller, so that comparisons are paired.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "agents/baselines/controller.h"
#include "envs/drone_env.h"
#include "experiments/run/policy_controller.h"

namespace airpilot {

struct EvaluationSummary {
  int legs = 0;
  double success_rate = 0.0;  // share of legs that settled
  double nav_error_m = 0.0;   // over the legs that did not diverge; NaN if all did
  // The other means are over all legs.
  double effective_speed_mps = 0.0;  // unsettled legs count as 0, as in the paper's plots
  double settling_time_s = 0.0;      // mean over settled legs; infinite when none settled
  double overshoot_m = 0.0;
  double energy_j = 0.0;
  double max_tilt_deg = 0.0;
  double crash_rate = 0.0;
  double diverged_rate = 0.0;        // share of legs whose physics diverged
  double invalid_action_rate = 0.0;  // share of legs with a non-finite action
  double mean_return = 0.0;          // per episode, the config's reward

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.legs, s.success_rate, s.nav_error_m, s.effective_speed_mps, s.settling_time_s,
          s.overshoot_m, s.energy_j, s.max_tilt_deg, s.crash_rate, s.diverged_rate,
          s.invalid_action_rate, s.mean_return);
  }
};

struct EvaluationResult {
  std::vector<LegMetrics> legs;
  std::vector<double> returns;
  EvaluationSummary summary;
};

// The k-th evaluation target: drawn uniformly in the task's target box from (seed, k), kept at
// least min_target_distance from the start.
Eigen::Vector3d EvaluationTarget(const TaskParams& task, uint64_t seed, int k);

// Flies `episodes` one-leg episodes, each ending when its leg settles or its time runs out; episode
// k goes to `target` if given, else to EvaluationTarget(seed, k), with the env seeded seed + k
// (wind, noise, randomisation). make_controller is called once per episode, so stateful controllers
// start fresh. on_step(k, env) sees episode k's env after every agent step.
EvaluationResult Evaluate(
    std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
    const std::function<std::unique_ptr<agents::Controller>()>& make_controller, int episodes,
    uint64_t seed, const std::optional<Eigen::Vector3d>& target = std::nullopt,
    const std::function<void(int, const DroneEnv&)>& on_step = {});

// Evaluate's episodes flown by a policy (a PolicyController of it), all together: at every agent
// step one call of `policy` for the episodes still flying (in episode order), whose envs then
// step together (DroneEnv::StepTogether). Each episode is the one Evaluate flies (env, seed,
// target, end), with the same numbers as long as the policy gives each row what it gives that
// row alone (RowByRow guarantees it). on_step(k, env) calls of different episodes interleave.
EvaluationResult EvaluateTogether(std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
                                  const BatchPolicyFunction& policy, int episodes, uint64_t seed,
                                  const std::optional<Eigen::Vector3d>& target = std::nullopt,
                                  const std::function<void(int, const DroneEnv&)>& on_step = {});

EvaluationSummary Summarise(const std::vector<LegMetrics>& legs,
                            const std::vector<double>& returns);

}  // namespace airpilot
