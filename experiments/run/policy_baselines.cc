#include "experiments/run/policy_baselines.h"

#include <algorithm>
#include <stdexcept>

#include "agents/baselines/fixed_controllers.h"
#include "common/errors.h"
#include "experiments/config/controllers.h"
#include "experiments/run/evaluation.h"
#include "experiments/run/policy_controller.h"

namespace airpilot {

PolicyFunction PolicyOf(std::shared_ptr<agents::PpoTrainer> policy) {
  const int obs_size = policy->layout().shape.observation_size;
  return [policy, obs = agents::BatchMatrix(1, obs_size), actions = agents::BatchMatrix()](
             const float* observation, float* action) mutable {
    for (int i = 0; i < obs.cols(); ++i) obs(0, i) = observation[i];
    policy->Act(obs, /*deterministic=*/true, actions);
    for (int i = 0; i < actions.cols(); ++i) action[i] = actions(0, i);
  };
}

std::function<void(int, const DroneEnv&)> RecordGainSchedule(const EnvConfig& config,
                                                             std::vector<GainSample>& schedule) {
  const double agent_dt = 1.0 / config.task.agent_rate_hz;
  const bool gains = config.task.ActionModeKind() == ActionMode::kGains;
  return [&schedule, agent_dt, gains](int k, const DroneEnv& env) {
    if (k != 0 || !gains) return;
    const PidGains& g = env.task_state().gains;
    const double pe = (env.target() - env.position()).norm();
    schedule.push_back({schedule.size() * agent_dt + agent_dt, pe, g.kp, g.ki, g.kd});
  };
}

agents::Gains SteadyStateGains(const PolicyFunction& policy, const RunConfig& config,
                               std::shared_ptr<const QuadrotorModel> model) {
  return SteadyStateGains(
      RowByRow(policy, config.env.task.ObservationSize(), TaskParams::kActionSize), config,
      std::move(model));
}

agents::Gains SteadyStateGains(const BatchPolicyFunction& policy, const RunConfig& config,
                               std::shared_ptr<const QuadrotorModel> model) {
  const int window = config.env.task.settle_steps;
  std::vector<std::vector<agents::Gains>> flown(config.train.eval_episodes);
  const EvaluationResult r = EvaluateTogether(model, config.env, policy, config.train.eval_episodes,
                                              static_cast<uint64_t>(config.train.eval_seed),
                                              std::nullopt, [&](int k, const DroneEnv& env) {
                                                const PidGains& g = env.task_state().gains;
                                                flown[k].push_back({g.kp, g.ki, g.kd});
                                              });
  agents::Gains sum{0, 0, 0};
  int legs = 0;
  for (size_t k = 0; k < r.legs.size(); ++k) {
    if (!r.legs[k].settled) continue;
    const std::vector<agents::Gains>& g = flown[k];
    // The leg ended on its settle step: its last `window` steps are the settling window.
    const size_t n = std::min<size_t>(window, g.size());
    for (size_t s = g.size() - n; s < g.size(); ++s) {
      for (int i = 0; i < 3; ++i) sum[i] += g[s][i] / static_cast<double>(n);
    }
    ++legs;
  }
  if (legs == 0) throw std::runtime_error("steady-state: the policy settled on no evaluation leg");
  for (double& v : sum) v /= legs;
  return sum;
}

ControllerFactory MakePolicyBaseline(const std::string& name,
                                     std::shared_ptr<agents::PpoTrainer> policy,
                                     const RunConfig& config,
                                     std::shared_ptr<const QuadrotorModel> model) {
  const agents::ActorCriticShape& shape = policy->layout().shape;
  if (shape.observation_size != config.env.task.ObservationSize() ||
      shape.action_size != TaskParams::kActionSize) {
    throw BadInputError("the policy takes " + std::to_string(shape.observation_size) +
                        " observations and gives " + std::to_string(shape.action_size) +
                        " actions; the config's task takes " +
                        std::to_string(config.env.task.ObservationSize()) +
                        " observations (task.observation = " + config.env.task.observation +
                        ") and " + std::to_string(TaskParams::kActionSize) +
                        " actions (the gains): a policy of another env or task; evaluate "
                        "with the config it was trained with");
  }
  return MakePolicyBaseline(name, PolicyOf(std::move(policy)), config, std::move(model));
}

ControllerFactory MakePolicyBaseline(const std::string& name, PolicyFunction policy,
                                     const RunConfig& config,
                                     std::shared_ptr<const QuadrotorModel> model,
                                     const BatchPolicyFunction& batch) {
  const std::string& mode = config.env.task.action_mode;
  const ControllerInfo& info = FindController(name);
  const std::string& needed = info.action_mode;
  if (mode != needed) {
    throw BadInputError("controller '" + name +
                        "' needs a policy trained with "
                        "task.action_mode = " +
                        needed + "; this one has " + mode);
  }
  if (info.build == ControllerBuild::kPolicy) {
    return [policy, name, mode] { return std::make_unique<PolicyController>(policy, name, mode); };
  }
  if (info.build == ControllerBuild::kSteadyState) {
    const agents::Gains g =
        batch ? SteadyStateGains(batch, config, model) : SteadyStateGains(policy, config, model);
    const PidGains gains{g[0], g[1], g[2]};
    const PidGainBounds bounds = config.env.task.gain_bounds();
    return [gains, bounds] { return std::make_unique<agents::FixedPidController>(gains, bounds); };
  }
  throw BadInputError("unknown policy controller '" + name + "'");
}

}  // namespace airpilot
