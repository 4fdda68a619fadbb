// `airpilot run`'s options and body, shared by the command and by `airpilot worker` (a sweep's
// child that runs several runs in turn, one RunOne call each).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "experiments/cli/cli_common.h"
#include "experiments/config/env_setup.h"

namespace airpilot {

struct RunCommandOptions {
  CommonOptions common;
  std::string file;
  std::string out;
  std::string work_dir;
  std::string videos_dir;
  std::string train_store;  // a training store shared with other runs ("" = none)
  int threads = 0;
  bool progress = false;
  // Where relative paths in the config resolve, for a config written elsewhere (a sweep's run in
  // its parts folder: the sweep file's folder); "" = the config file's own folder.
  std::string config_folder;
  // Parsed models, kept across a worker's runs (models are immutable once loaded); a fresh cache
  // when null.
  std::shared_ptr<ModelCache> models;
};

// One run: config -> train if needed, evaluate -> the results file `out`; an exit code. Throws
// as the command's errors (RunGuarded turns them into messages and codes). train.learner = sb3
// replaces this process with the Python learner (exec), which then ends it with its own status.
int RunOne(const RunCommandOptions& o);

// Replaces this process with `/usr/bin/python3 -m airpilot.sb3_run ARGS` (the airpilot package,
// found beside this executable, first on PYTHONPATH; one OpenMP / BLAS thread); returns only by
// throwing: BadInputError when this build has no Python package, std::runtime_error when python3
// cannot be started. RunOne's SB3 runs and `airpilot worker --learner sb3` start it so.
void ExecPythonLearner(const std::vector<std::string>& module_args);

}  // namespace airpilot
