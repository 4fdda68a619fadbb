// A run's config file + sets (or a resolved config's text) -> the checked RunConfig, with what
// every run derives from [run] filled in: the config `airpilot run` and each sweep run start from.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "experiments/config/env_setup.h"

namespace airpilot {

// What every run derives from [run]: the seeds of the policy and envs, and the action mode of
// the controller. Applied after loading, before the config is printed and hashed.
void DeriveRunConfig(RunConfig& config);

// A run's config as `airpilot run` loads it: the file (its [sweep] table ignored) and `sets`,
// then DeriveRunConfig; `toml` receives the resolved config, whose hash is the run id.
// relative_to: as config::LoadConfig's (a sweep's run resolves paths as its sweep file does).
RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& sets,
                        std::shared_ptr<ModelCache> models, std::string& toml,
                        const std::string& relative_to = "");

// Loads a run's resolved config (from a sweep's plan or an HDF5 file); source names it in errors.
RunConfig LoadResolvedRunConfig(const std::string& toml, const std::string& source,
                                std::shared_ptr<ModelCache> models = nullptr);

}  // namespace airpilot
