// `airpilot eval`: config + controller + seeded evaluation targets (or one target) + wind ->
// one-leg flights -> the metrics per leg and their means, as a table or one JSON object.
#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>

#include "experiments/cli/cli_common.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/controllers.h"
#include "experiments/config/env_setup.h"
#include "experiments/results/evaluation_json.h"
#include "experiments/results/metrics_report.h"
#include "experiments/results/record_fields.h"
#include "experiments/run/baselines.h"
#include "experiments/run/evaluation_report.h"
#include "experiments/run/policy_baselines.h"
#include "experiments/run/training.h"

namespace airpilot {
namespace {

struct EvalOptions {
  CommonOptions common;
  std::string controller = "px4-default";
  std::string checkpoint;      // for airpilot, pure-drl and steady-state
  std::vector<double> target;  // empty: the seeded evaluation targets
  int episodes = 10;
  double wind = 0.0;  // m/s, mean wind from a random heading per episode
  uint64_t seed = 1000;
};

int RunEval(const EvalOptions& o) {
  std::vector<std::string> sets = o.common.sets;
  if (o.wind > 0) {
    sets.push_back("disturbances.wind_mode=random_heading");
    sets.push_back(fmt::format("disturbances.wind_speed_max={}", o.wind));
  }
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config);
  LoadedPolicy loaded;
  const ControllerInfo& controller = FindController(o.controller);
  if (controller.needs_policy) {
    if (o.checkpoint.empty()) {
      throw std::invalid_argument("--controller " + o.controller + " needs --checkpoint FILE");
    }
    loaded = LoadPolicy(o.checkpoint);
  } else {
    sets.push_back("task.action_mode=" + controller.action_mode);
  }
  if (o.common.config.empty() && !loaded.config_toml.empty()) {
    // The policy's own training config, so that observations and actions mean what they meant.
    config::LoadConfigText(loaded.config_toml, o.checkpoint, sets, sections);
  } else {
    config::LoadConfig(o.common.config, sets, sections);
  }
  std::shared_ptr<const CloverModel> model = LoadModel(config.env);
  std::optional<Eigen::Vector3d> target;
  if (!o.target.empty()) target = Eigen::Vector3d(o.target[0], o.target[1], o.target[2]);
  const ControllerFactory factory =
      loaded.policy ? MakePolicyBaseline(o.controller, loaded.policy, config, model)
                    : MakeBaseline(o.controller, model, config.env, config.baselines);
  const EvaluationReport report = RunEvaluationReport(o.controller, factory, config.env, model,
                                                      o.episodes, o.seed, o.wind, target);
  const EvaluationResult& r = report.result;
  const double wall_s = report.wall_s;
  if (o.common.json) {
    fmt::print("{}\n", EvaluationJson(report));
    return kExitOk;
  }
  fmt::print("controller {}: {} episode(s) from ({}, {}, {}), wind {} m/s, seed {} ({:.2f} s)\n",
             o.controller, o.episodes, config.env.task.start[0], config.env.task.start[1],
             config.env.task.start[2], o.wind, o.seed, wall_s);
  fmt::print("{}mean: {}\n", LegTable(r.legs), SummaryLine(r.summary));
  return kExitOk;
}

}  // namespace

void RegisterEvalCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "fly one controller over the seeded evaluation targets and print the metrics");
  AddCommonOptions(cmd, options->common);
  AddControllerOptions(cmd, options->controller, options->checkpoint);
  cmd->add_option("--target", options->target, "one target x,y,z in m (ENU) for every episode")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--episodes", options->episodes, "episodes (one leg each)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--wind", options->wind, "mean wind in m/s from a random heading per episode")
      ->check(CLI::Range(0.0, 30.0));
  cmd->add_option("--seed", options->seed, "evaluation seed: targets and env seeds");
  cmd->callback(
      [options, exit_code] { *exit_code = RunGuarded("eval", [&] { return RunEval(*options); }); });
}

}  // namespace airpilot
