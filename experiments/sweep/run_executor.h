// Run executor: one resolved run config -> (train a policy if the controller needs one, with our
// PPO; SB3 runs train in Python and join at EvaluateRun) -> evaluation of the controller on the
// run's seeded targets, storing the first flights -> the RunRecord the results file holds. The same
// code runs a sweep's child and the in-process reference of the sweep benchmark.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "experiments/config/env_setup.h"
#include "experiments/results/results_file.h"
#include "experiments/run/baselines.h"
#include "experiments/run/policy_controller.h"
#include "experiments/sweep/run_inputs.h"

namespace airpilot {

struct RunProgress {
  std::string phase;  // "train", "tune", "evaluate"
  int64_t done = 0;
  int64_t total = 0;
};

struct RunOptions {
  std::string work_dir;    // training checkpoints go to work_dir (resumed from there if present)
  int threads = 0;         // VecEnv threads; 0 keeps the config's
  std::string videos_dir;  // where render.videos MP4s go ("" renders none)
  // A training store folder (training_store.h) shared with other runs: "" trains every run alone.
  std::string train_store;
  std::function<void(const RunProgress&)> on_progress;
  // What the run repaired on its way (a damaged training-store snapshot set aside), for its log.
  std::function<void(const std::string&)> on_warning;
};

// `config` must be what config_toml loads to (the id hashes config_toml and the model files the
// run reads, read before anything else: run_inputs.h); `models`
// holds the model its validation loaded, so that a run loads it once. Throws what training and
// evaluation throw.
RunRecord ExecuteRun(RunConfig config, const std::string& config_toml, const RunOptions& options,
                     std::shared_ptr<ModelCache> models = nullptr);

// The same from the resolved config text alone (config errors as config::ConfigError).
RunRecord ExecuteRun(const std::string& config_toml, const std::string& source,
                     const RunOptions& options);

// The part of a run after its controller exists: the evaluation on the run's seeded targets, the
// stored flights and videos, into a RunRecord that holds `training` (none for a fixed
// controller). ExecuteRun ends with it, and so does an SB3 run (python/airpilot/sb3_run.py).
// `inputs` are the run's model files as hashed when it started (nullptr: read now); the record's
// id is RunId(config_toml, inputs). `together`, when given, is the policy the factory's
// controllers fly, for many rows at once (row i's action from row i alone: an SB3 policy's
// predict): the episodes then fly together (EvaluateTogether), one call per agent step for those
// still flying, with the numbers each gets flown alone.
RunRecord EvaluateRun(const RunConfig& config, const std::string& config_toml,
                      const ControllerFactory& factory, std::optional<TrainingCurves> training,
                      const RunOptions& options, std::shared_ptr<const QuadrotorModel> model,
                      const RunInputs* inputs = nullptr, const BatchPolicyFunction& together = {});

// A results file holding one run (as `airpilot run` writes it), written atomically to `out`.
void WriteRunFile(const std::string& out, const std::string& config_toml, const RunRecord& record);

}  // namespace airpilot
