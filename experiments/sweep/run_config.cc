#include "experiments/sweep/run_config.h"

#include "experiments/config/config_loader.h"
#include "experiments/config/controllers.h"
#include "experiments/config/toml_writer.h"
#include "experiments/run/baselines.h"

namespace airpilot {

void DeriveRunConfig(RunConfig& c) {
  c.ppo.seed = c.run.seed;
  c.env.vec_env.seed = c.run.seed;
  c.pendulum.seed = c.run.seed;
  c.baselines.tune_seed = c.run.seed;  // tuned-pid's search and training targets
  c.env.task.action_mode = FindController(c.run.controller).action_mode;
}

RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& sets,
                        std::shared_ptr<ModelCache> models, std::string& toml,
                        const std::string& relative_to) {
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config, std::move(models));
  config::LoadConfig(path, sets, sections, {"sweep"}, {}, relative_to);
  DeriveRunConfig(config);
  toml = config::ToToml(sections);
  return config;
}

RunConfig LoadResolvedRunConfig(const std::string& toml, const std::string& source,
                                std::shared_ptr<ModelCache> models) {
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config, std::move(models));
  config::LoadConfigText(toml, source, {}, sections);
  return config;
}

}  // namespace airpilot
