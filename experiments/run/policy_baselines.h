// Policy baselines: a trained checkpoint -> the controllers that fly it: "airpilot" (gains),
// "pure-drl" (velocity setpoints) and "steady-state" (the gains the AirPilot policy settles to,
// held constant), plus the gain schedule of a leg for the paper's Figure 17.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agents/baselines/gain_tuner.h"
#include "agents/ppo/ppo_trainer.h"
#include "common/errors.h"
#include "envs/drone_env.h"
#include "experiments/config/env_setup.h"
#include "experiments/run/baselines.h"
#include "experiments/run/policy_controller.h"

namespace airpilot {

// One agent step of a leg as the policy flew it.
struct GainSample {
  double time_s = 0.0;  // since the leg began
  double pe_m = 0.0;    // position error |target - position|
  double kp = 0.0, ki = 0.0, kd = 0.0;
};

// The steady-state gains: fly the policy over the evaluation targets of config.train; for each
// leg that settled, the mean gains over its settling window (its last settle_steps agent steps);
// their mean over those legs. Throws std::runtime_error if no leg settled. The episodes fly
// together (EvaluateTogether): a one-row policy is called row by row, a batch policy once per
// agent step for the episodes still flying, with the numbers each row gets alone.
agents::Gains SteadyStateGains(const BatchPolicyFunction& policy, const RunConfig& config,
                               std::shared_ptr<const QuadrotorModel> model);
agents::Gains SteadyStateGains(const PolicyFunction& policy, const RunConfig& config,
                               std::shared_ptr<const QuadrotorModel> model);

// An Evaluate on_step that records the first episode's gains (gains action mode only) into
// `schedule`, which must outlive the evaluation.
std::function<void(int, const DroneEnv&)> RecordGainSchedule(const EnvConfig& config,
                                                             std::vector<GainSample>& schedule);

// "airpilot", "pure-drl" or "steady-state" flying `policy`; the config's task.action_mode must
// be the one the policy was trained for. The first form checks the PPO policy's sizes against
// the config's task (BadInputError naming both).
ControllerFactory MakePolicyBaseline(const std::string& name,
                                     std::shared_ptr<agents::PpoTrainer> policy,
                                     const RunConfig& config,
                                     std::shared_ptr<const QuadrotorModel> model);
// `batch`, when given, is `policy` for many rows at once (row i's action from row i alone): the
// steady-state search then flies with it.
ControllerFactory MakePolicyBaseline(const std::string& name, PolicyFunction policy,
                                     const RunConfig& config,
                                     std::shared_ptr<const QuadrotorModel> model,
                                     const BatchPolicyFunction& batch = {});

}  // namespace airpilot
