// Run executor: one resolved run config -> (train a policy if the controller needs one) ->
// evaluation of the controller on the run's seeded targets, storing the first flights ->
// the RunRecord the results file holds. The same code runs a sweep's child and the in-process
// reference of the sweep benchmark.
#pragma once

#include <functional>
#include <string>

#include "experiments/results_file.h"

namespace airpilot {

struct RunProgress {
  std::string phase;  // "train", "tune", "evaluate"
  int64_t done = 0;
  int64_t total = 0;
};

struct RunOptions {
  std::string work_dir;  // training checkpoints go to work_dir (resumed from there if present)
  int threads = 0;       // VecEnv threads; 0 keeps the config's
  std::function<void(const RunProgress&)> on_progress;
};

bool ControllerTrains(const std::string& controller);

// Throws what training and evaluation throw; config errors as config::ConfigError.
RunRecord ExecuteRun(const std::string& config_toml, const std::string& source,
                     const RunOptions& options);

}  // namespace airpilot
