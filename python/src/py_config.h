// Config for the bindings: config path + `--set` overrides -> the validated RunConfig and its
// model, exactly as the command line loads them (errors as config::ConfigError, which the module
// turns into ValueError with the same message).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "experiments/config/env_setup.h"

namespace airpilot::python {

// Models by resolved path for the life of the module: a model load (textures included) costs
// tens of milliseconds, and a Python user makes many envs of one model.
std::shared_ptr<ModelCache> Models();

struct LoadedRun {
  RunConfig config;
  std::string toml;                             // the resolved config
  std::shared_ptr<const QuadrotorModel> model;  // null unless asked for
};

// `config_path` "" for the defaults. A sweep file's [sweep] table is ignored (its base config is
// what an env is made of); the env's seeds and action mode are the config's own ([run] derives
// them only for an experiment run).
LoadedRun Load(const std::string& config_path, const std::vector<std::string>& sets,
               bool needs_model);

std::string ResolveConfig(const std::string& config_path, const std::vector<std::string>& sets);

}  // namespace airpilot::python
