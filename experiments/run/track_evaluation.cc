#include "experiments/run/track_evaluation.h"

#include <cmath>

#include "common/errors.h"
#include "experiments/config/controllers.h"

namespace airpilot {

agents::ControllerInput TrackControllerInput(const TrackEnv& env, const std::vector<float>& obs) {
  const TrackTask& task = env.task();
  const disturbances::Measurement relative = task.RelativeMeasurement(env.drone().measurement());
  agents::ControllerInput input;
  input.observation = obs.data();
  input.observation_size = env.observation_size();
  input.target = task.reference().position;
  input.position = relative.position;
  input.velocity = relative.velocity;
  input.dt = task.agent_dt();
  input.moving_target = true;
  return input;
}

TrackEvaluationResult EvaluateTrack(std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
                                    const TrackParams& track,
                                    const ControllerFactory& make_controller, int episodes,
                                    uint64_t seed,
                                    const std::function<void(int, const TrackEnv&)>& on_step) {
  TrackEvaluationResult result;
  for (int k = 0; k < episodes; ++k) {
    std::unique_ptr<agents::Controller> controller = make_controller();
    config.task.action_mode = controller->action_mode();
    TrackEnv env(model, config, TrackParamsOf(config, track), seed + static_cast<uint64_t>(k));
    std::vector<float> obs(env.observation_size());
    float action[TrackEnv::action_size()];
    env.Reset(obs.data());
    for (;;) {
      controller->Act(TrackControllerInput(env, obs), action);
      const StepResult r = env.Step(action, obs.data());
      if (on_step) on_step(k, env);
      if (r.terminated || r.truncated) break;
    }
    result.episodes.push_back(env.info().metrics);
    result.returns.push_back(env.info().episode_return);
  }
  result.summary = SummariseTrack(result.episodes, result.returns);
  return result;
}

agents::GainTunerResult TuneTrackingPidGains(std::shared_ptr<const QuadrotorModel> model,
                                             const EnvConfig& config, const TrackParams& track,
                                             const BaselineParams& p) {
  const TaskParams& t = config.task;
  const auto score = [&](const agents::Gains& g) {
    const TrackSummary s = EvaluateTrack(model, config, track, FixedPid(g, t), p.tune_targets,
                                         static_cast<uint64_t>(p.tune_seed))
                               .summary;
    const double failed = s.crash_share + s.diverged_share;
    // All episodes diverged: no error to rank by, only the failure.
    const double error = std::isfinite(s.rms_error_m) ? s.rms_error_m : 1e3;
    return -error - failed;
  };
  agents::GainTunerParams tp;
  tp.budget = p.tune_budget;
  tp.population = p.tune_population;
  tp.elites = p.tune_elites;
  tp.seed = static_cast<uint64_t>(p.tune_seed);
  return agents::TuneGains(score, {t.kp_min, t.ki_min, t.kd_min}, {t.kp_max, t.ki_max, t.kd_max},
                           {p.kp, p.ki, p.kd}, tp);
}

agents::Gains TrackSteadyStateGains(const PolicyFunction& policy,
                                    std::shared_ptr<const QuadrotorModel> model,
                                    const EnvConfig& config, const TrackParams& track, int episodes,
                                    uint64_t seed) {
  agents::Gains all{0, 0, 0}, after{0, 0, 0};
  long n_all = 0, n_after = 0;
  const auto record = [&](int, const TrackEnv& env) {
    const PidGains& g = env.task_state().gains;
    const agents::Gains v{g.kp, g.ki, g.kd};
    const bool past_first_lap = env.task().time() > track.period;
    for (int i = 0; i < 3; ++i) {
      all[i] += v[i];
      if (past_first_lap) after[i] += v[i];
    }
    ++n_all;
    n_after += past_first_lap;
  };
  const ControllerFactory flies = [&policy] {
    return std::make_unique<PolicyController>(policy, "airpilot", "gains");
  };
  EvaluateTrack(model, config, track, flies, episodes, seed, record);
  agents::Gains mean{0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    mean[i] = n_after > 0 ? after[i] / n_after : (n_all > 0 ? all[i] / n_all : 0.0);
  }
  return mean;
}

ControllerFactory MakeTrackController(const std::string& name,
                                      std::shared_ptr<const QuadrotorModel> model,
                                      const EnvConfig& config, const TrackParams& track,
                                      const BaselineParams& params, const PolicyFunction& policy) {
  const ControllerInfo& info = FindController(name);
  switch (info.build) {
    case ControllerBuild::kPx4Default:
    case ControllerBuild::kFixedPid:
    case ControllerBuild::kPaperPid:
      return MakeBaseline(name, model, config, params);
    case ControllerBuild::kTunedPid:
      return FixedPid(TuneTrackingPidGains(model, config, track, params).best, config.task);
    case ControllerBuild::kPolicy:
    case ControllerBuild::kSteadyState:
      break;
  }
  if (!policy) throw BadInputError("controller '" + name + "' needs a trained policy");
  if (info.build == ControllerBuild::kSteadyState) {
    EnvConfig c = config;
    c.task.action_mode = "gains";
    return FixedPid(TrackSteadyStateGains(policy, model, c, track, params.tune_targets,
                                          static_cast<uint64_t>(params.tune_seed)),
                    config.task);
  }
  return [policy, name, mode = info.action_mode] {
    return std::make_unique<PolicyController>(policy, name, mode);
  };
}

}  // namespace airpilot
