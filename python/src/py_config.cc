#include "py_config.h"

#include "experiments/config/config_loader.h"
#include "experiments/config/toml_writer.h"

namespace airpilot::python {

std::shared_ptr<ModelCache> Models() {
  static auto cache = std::make_shared<ModelCache>();
  return cache;
}

LoadedRun Load(const std::string& config_path, const std::vector<std::string>& sets,
               bool needs_model) {
  LoadedRun run;
  std::vector<config::Section> sections = RunSections(run.config, Models());
  config::LoadConfig(config_path, sets, sections, {"sweep"});
  run.toml = config::ToToml(sections);
  if (needs_model) run.model = LoadModel(run.config.env, Models());
  return run;
}

std::string ResolveConfig(const std::string& config_path, const std::vector<std::string>& sets) {
  return Load(config_path, sets, /*needs_model=*/false).toml;
}

}  // namespace airpilot::python
