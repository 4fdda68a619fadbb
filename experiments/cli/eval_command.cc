// `airpilot eval`: config + controller + seeded evaluation targets (or one target) + wind ->
// one-leg flights -> the metrics per leg and their means, as a table or one JSON object.
#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>

#include "common/errors.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/controller_setup.h"
#include "experiments/cli/flag_overrides.h"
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

// --target, --episodes, --seed and --wind stand for config keys (flag_overrides.h) and are read
// back from the resolved config, so only the controller's flags are kept here.
struct EvalOptions {
  CommonOptions common;
  std::string controller = "px4-default";
  std::string checkpoint;  // for airpilot, pure-drl and steady-state
};

int RunEval(const EvalOptions& o, const CLI::App& cmd) {
  FlagOverrides flags(cmd);
  flags.Add("--episodes", {"evaluation.episodes"});
  flags.Add("--seed", {"evaluation.seed"});
  if (flags.Add("--target", {"evaluation.target"})) {
    flags.AddDerived(flags.Named("--target"), "evaluation.targets=fixed");
  }
  const bool wind = flags.Add("--wind", {"disturbances.wind_speed_max"});
  if (wind) flags.AddDerived(flags.Named("--wind"), "disturbances.wind_mode=random_heading");
  RunConfig config;
  const ControllerSetup setup =
      SetUpController(o.common, o.controller, o.checkpoint, flags, config);
  // eval flies the drone's legs: a task evaluated otherwise (track) is refused, not flown as legs.
  if (config.env_entry().evaluation != EvaluationKind::kLegs) {
    throw BadInputError("train.task = \"" + config.env_entry().name +
                        "\": airpilot eval flies the drone's legs; this task is evaluated "
                        "otherwise (docs/tracking.md for track): train it with `airpilot train`");
  }
  const std::shared_ptr<const QuadrotorModel>& model = setup.model;
  const EvaluationParams& e = config.evaluation;
  std::optional<Eigen::Vector3d> target;
  if (e.targets == "fixed") target = Eigen::Vector3d(e.target[0], e.target[1], e.target[2]);
  const double wind_mps = wind ? config.env.disturbances.wind_speed_max : 0.0;
  const uint64_t seed = static_cast<uint64_t>(e.seed);
  const ControllerFactory& factory = setup.factory;
  const EvaluationReport report = RunEvaluationReport(o.controller, factory, config.env, model,
                                                      e.episodes, seed, wind_mps, target);
  const EvaluationResult& r = report.result;
  const double wall_s = report.wall_s;
  if (o.common.json) {
    fmt::print("{}\n", EvaluationJson(report));
    return kExitOk;
  }
  fmt::print("controller {}: {} episode(s) from ({}, {}, {}), wind {} m/s, seed {} ({:.2f} s)\n",
             o.controller, e.episodes, config.env.task.start[0], config.env.task.start[1],
             config.env.task.start[2], wind_mps, seed, wall_s);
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
  // Each stands for its config key, whose rules check it (flag_overrides.h).
  cmd->add_option("--target",
                  "one target x,y,z in m (ENU) for every episode, inside the arena "
                  "(evaluation.target with evaluation.targets = fixed)")
      ->delimiter(',')
      ->expected(3)
      ->type_name("FLOAT");
  cmd->add_option("--episodes", "episodes, one leg each (evaluation.episodes)")->type_name("K");
  cmd->add_option("--wind",
                  "mean wind in m/s from a random heading per episode "
                  "(disturbances.wind_speed_max with wind_mode = random_heading)")
      ->type_name("M");
  cmd->add_option("--seed", "evaluation seed: targets and env seeds (evaluation.seed)")
      ->type_name("S");
  cmd->callback([options, exit_code, cmd] {
    *exit_code = RunGuarded("eval", [&] { return RunEval(*options, *cmd); });
  });
}

}  // namespace airpilot
