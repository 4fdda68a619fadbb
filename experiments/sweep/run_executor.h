// Run executor: one resolved run config -> (train a policy if the controller needs one) ->
// evaluation of the controller on the run's seeded targets, storing the first flights ->
// the RunRecord the results file holds. The same code runs a sweep's child and the in-process
// reference of the sweep benchmark.
#pragma once

#include <functional>
#include <string>

#include "experiments/config/env_setup.h"
#include "experiments/results/results_file.h"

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
  std::function<void(const RunProgress&)> on_progress;
};

// `config` must be what config_toml loads to (the id is the hash of config_toml); `models`
// holds the model its validation loaded, so that a run loads it once. Throws what training and
// evaluation throw.
RunRecord ExecuteRun(RunConfig config, const std::string& config_toml, const RunOptions& options,
                     std::shared_ptr<ModelCache> models = nullptr);

// The same from the resolved config text alone (config errors as config::ConfigError).
RunRecord ExecuteRun(const std::string& config_toml, const std::string& source,
                     const RunOptions& options);

}  // namespace airpilot
