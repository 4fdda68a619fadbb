// `airpilot train`: config + overrides -> PPO on an env of the registry -> OUT/final.ckpt
// and the final evaluation, as text or one JSON object (metric names of docs/metrics.md).
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "common/errors.h"
#include "common/output_lock.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/flag_overrides.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/toml_writer.h"
#include "experiments/results/json_writer.h"
#include "experiments/results/metrics_report.h"
#include "experiments/results/record_fields.h"
#include "experiments/run/checkpoint.h"
#include "experiments/run/training.h"
#include "experiments/sweep/run_inputs.h"

namespace airpilot {
namespace {

// --task, --env, --timesteps, --seed and --threads stand for config keys (flag_overrides.h).
struct TrainCommandOptions {
  CommonOptions common;
  TrainOptions train;
};

// The final evaluation's means, mean_return first, then the others of the env's metric table
// (the pendulum's has only its return).
void WriteEvaluation(JsonWriter& j, const EvaluationSummary& s, const EnvEntry& env) {
  WriteFields(j, SummaryFields(), s,
              [](const Field<EvaluationSummary>& f) { return f.name == "mean_return"; });
  WriteFields(j, SummaryFields(), s, [&env](const Field<EvaluationSummary>& f) {
    return f.name != "legs" && f.name != "mean_return" &&
           std::find(env.metrics.begin(), env.metrics.end(), f.name) != env.metrics.end();
  });
}

int RunTrain(const TrainCommandOptions& o, const CLI::App& cmd) {
  FlagOverrides flags(cmd);
  flags.Add("--task", {"train.task"});
  flags.Add("--env", {"train.env"});
  flags.Add("--timesteps", {"train.timesteps"});
  flags.Add("--seed", {"ppo.seed", "vec_env.seed", "pendulum.seed"});
  flags.Add("--threads", {"vec_env.threads"});
  // One training per folder, and a finished one is not replaced (a run's own work folder, which
  // a sweep may retrain into, is the sweep's to lock).
  std::filesystem::create_directories(std::filesystem::absolute(o.train.out_dir).parent_path());
  OutputLock lock(o.train.out_dir, "train");
  const std::string final_path = o.train.out_dir + "/final.ckpt";
  const bool resumable = std::filesystem::exists(o.train.out_dir + "/checkpoint.ckpt");
  if (!o.train.resume && !resumable && std::filesystem::exists(final_path)) {
    throw BadInputError(final_path + " exists: choose another --out (nothing was overwritten)");
  }
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config);
  if (o.train.resume && o.common.config.empty()) {
    // Resuming without --config: the run's own config, as its checkpoint stored it.
    const std::string path = o.train.out_dir + "/checkpoint.ckpt";
    const std::string stored = ReadCheckpointFile(
        path, [](std::istream&) {}, false);
    config::LoadConfigText(stored, path, o.common.sets, sections, {}, flags.list());
  } else {
    config::LoadConfig(o.common.config, o.common.sets, sections, {}, flags.list());
  }
  CheckTrainingInputs(o.train.out_dir, o.train.resume,
                      ReadRunInputs(config.env.model));  // before its first checkpoint
  const TrainResult r = RunTraining(config, config::ToToml(sections), o.train);
  const EnvEntry& env = config.env_entry();
  if (o.common.json) {
    JsonWriter j;
    j.BeginObject()
        .Value("env", config.train.env)
        .Value("task", env.name)
        .Value("timesteps", static_cast<long>(r.timesteps))
        .Value("wall_s", r.wall_s)
        .Value("final_checkpoint", r.final_checkpoint)
        .Value("episodes",
               static_cast<long>(r.curves.updates.empty() ? 0 : r.curves.updates.back().episodes))
        .Value("updates", static_cast<long>(r.curves.updates.size()));
    WriteEvaluation(j, r.final_evaluation, env);
    j.EndObject();
    fmt::print("{}\n", j.str());
    return kExitOk;
  }
  const EvaluationSummary& s = r.final_evaluation;
  fmt::print("trained {} for {} steps in {:.2f} s ({} updates, {} episodes); final policy: {}\n",
             env.name, r.timesteps, r.wall_s, r.curves.updates.size(),
             r.curves.updates.empty() ? 0 : r.curves.updates.back().episodes, r.final_checkpoint);
  if (env.evaluation == EvaluationKind::kEpisodeReturns) {
    fmt::print("evaluation: mean return {:.1f} over {} episodes\n", s.mean_return,
               config.train.eval_episodes);
  } else {
    fmt::print("evaluation: {}\n", SummaryLine(s));
  }
  return kExitOk;
}

}  // namespace

void RegisterTrainCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<TrainCommandOptions>();
  CLI::App* cmd = app.add_subcommand("train", "train a PPO policy (the AirPilot gain policy)");
  AddCommonOptions(cmd, options->common);
  // Each stands for its config keys, whose rules check it (flag_overrides.h).
  cmd->add_option("--task", "the env registry's task, e.g. goto or pendulum (train.task)")
      ->type_name("TASK");
  cmd->add_option("--env", "clover or pendulum (train.env, the key before train.task)")
      ->type_name("ENV");
  cmd->add_option("--timesteps", "env steps in all (train.timesteps)")->type_name("N");
  cmd->add_option("--seed",
                  "seed of the policy and the envs (ppo.seed, vec_env.seed, pendulum.seed)")
      ->type_name("S");
  cmd->add_option("--threads", "threads stepping the envs (vec_env.threads)")->type_name("T");
  cmd->add_option("--out", options->train.out_dir, "output folder (checkpoints, final.ckpt)")
      ->check(NonEmptyPath());
  cmd->add_flag("--resume", options->train.resume, "continue the run in --out from its checkpoint");
  cmd->callback([options, exit_code, cmd] {
    *exit_code = RunGuarded("train", [&] { return RunTrain(*options, *cmd); });
  });
}

}  // namespace airpilot
