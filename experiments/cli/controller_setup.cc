#include "experiments/cli/controller_setup.h"

#include "common/errors.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/controllers.h"
#include "experiments/config/toml_writer.h"
#include "experiments/run/policy_baselines.h"
#include "experiments/run/training.h"

namespace airpilot {

ControllerSetup SetUpController(const CommonOptions& common, const std::string& controller,
                                const std::string& checkpoint, FlagOverrides& flags,
                                RunConfig& config) {
  return SetUpController(common, controller, checkpoint, flags, config, RunSections(config));
}

ControllerSetup SetUpController(const CommonOptions& common, const std::string& controller,
                                const std::string& checkpoint, FlagOverrides& flags,
                                RunConfig& config, std::vector<config::Section> sections) {
  // The controller is the run's: the stored or printed config then describes this flight.
  flags.AddDerived("--controller " + controller, "run.controller=" + controller);
  LoadedPolicy loaded;
  const ControllerInfo& info = FindController(controller);
  if (info.needs_policy) {
    if (checkpoint.empty()) {
      throw BadInputError("--controller " + controller + " needs --checkpoint FILE");
    }
    loaded = LoadPolicy(checkpoint);
  } else {
    flags.AddDerived("--controller " + controller, "task.action_mode=" + info.action_mode);
  }
  if (common.config.empty() && !loaded.config_toml.empty()) {
    // The policy's own training config, so that observations and actions mean what they meant.
    config::LoadConfigText(loaded.config_toml, checkpoint, common.sets, sections, {}, flags.list());
  } else {
    config::LoadConfig(common.config, common.sets, sections, {}, flags.list());
  }
  ControllerSetup setup;
  setup.config_toml = config::ToToml(sections);
  setup.model = LoadModel(config.env);
  setup.factory = loaded.policy
                      ? MakePolicyBaseline(controller, loaded.policy, config, setup.model)
                      : MakeBaseline(controller, setup.model, config.env, config.baselines);
  return setup;
}

}  // namespace airpilot
