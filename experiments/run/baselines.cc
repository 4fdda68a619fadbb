#include "experiments/run/baselines.h"

#include <stdexcept>

#include "agents/baselines/fixed_controllers.h"
#include "agents/baselines/paper_pid_controller.h"
#include "common/errors.h"
#include "experiments/config/controllers.h"
#include "experiments/run/evaluation.h"

namespace airpilot {

ControllerFactory FixedPid(const agents::Gains& g, const TaskParams& task) {
  const PidGains gains{g[0], g[1], g[2]};
  const PidGainBounds bounds = task.gain_bounds();
  // Constructed once here so that gains outside the env's range fail before any flight.
  agents::FixedPidController check(gains, bounds);
  return [gains, bounds] { return std::make_unique<agents::FixedPidController>(gains, bounds); };
}

agents::GainTunerResult TunePidGains(std::shared_ptr<const QuadrotorModel> model,
                                     const EnvConfig& config, const BaselineParams& p) {
  EnvConfig c = config;
  c.task.action_mode = "gains";
  const TaskParams& t = c.task;
  const auto score = [&](const agents::Gains& g) {
    const EvaluationResult r =
        Evaluate(model, c, FixedPid(g, t), p.tune_targets, static_cast<uint64_t>(p.tune_seed));
    return r.summary.effective_speed_mps - 0.1 * r.summary.nav_error_m;
  };
  agents::GainTunerParams tp;
  tp.budget = p.tune_budget;
  tp.population = p.tune_population;
  tp.elites = p.tune_elites;
  tp.seed = static_cast<uint64_t>(p.tune_seed);
  return agents::TuneGains(score, {t.kp_min, t.ki_min, t.kd_min}, {t.kp_max, t.ki_max, t.kd_max},
                           {p.kp, p.ki, p.kd}, tp);
}

ControllerFactory MakeBaseline(const std::string& name, std::shared_ptr<const QuadrotorModel> model,
                               const EnvConfig& config, const BaselineParams& params) {
  const ControllerInfo* info = LookupController(name);
  switch (info ? info->build : ControllerBuild::kPolicy) {
    case ControllerBuild::kPx4Default:
      return [] { return std::make_unique<agents::Px4DefaultController>(); };
    case ControllerBuild::kFixedPid:
      return FixedPid({params.kp, params.ki, params.kd}, config.task);
    case ControllerBuild::kTunedPid:
      return FixedPid(TunePidGains(model, config, params).best, config.task);
    case ControllerBuild::kPaperPid: {
      const PaperPidParams& p = params.paper_pid;
      const PidGains gains{p.kp, p.ki, p.kd};
      agents::PaperPidController check(gains, p.integral_limit);  // bad gains fail before flying
      return [gains, limit = p.integral_limit] {
        return std::make_unique<agents::PaperPidController>(gains, limit);
      };
    }
    case ControllerBuild::kPolicy:
    case ControllerBuild::kSteadyState:
      break;  // not a baseline: MakePolicyBaseline's, or no controller at all
  }
  throw BadInputError("unknown controller '" + name + "'");
}

}  // namespace airpilot
