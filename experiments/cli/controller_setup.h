// Controller setup: --controller / --checkpoint + --config / --set + a command's flags that
// stand for config keys -> the resolved run config (a policy's own training config when no
// --config is given), the model and the controller's factory. What `airpilot eval` and
// `airpilot fly` share, so that both fly the very same controller.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "experiments/cli/cli_common.h"
#include "experiments/cli/flag_overrides.h"
#include "experiments/config/env_setup.h"
#include "experiments/run/baselines.h"

namespace airpilot {

struct ControllerSetup {
  std::shared_ptr<const QuadrotorModel> model;
  ControllerFactory factory;
  std::string config_toml;  // the resolved config, every section (what a results file stores)
};

// `flags` holds the command's own overrides already; the controller's are added here. Loads
// into `config` (whose sections bind to it). Throws BadInputError (an unknown controller, a
// missing or foreign checkpoint, a bad config key or flag).
ControllerSetup SetUpController(const CommonOptions& common, const std::string& controller,
                                const std::string& checkpoint, FlagOverrides& flags,
                                RunConfig& config);
// The same with the caller's sections, bound to `config` and whatever else they describe (a
// mission's RunSections plus [planner] and [mission]: MissionSections).
ControllerSetup SetUpController(const CommonOptions& common, const std::string& controller,
                                const std::string& checkpoint, FlagOverrides& flags,
                                RunConfig& config, std::vector<config::Section> sections);

}  // namespace airpilot
