#include "experiments/cli/cli_common.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "envs/clover_model.h"
#include "experiments/config/config_error.h"
#include "experiments/config/controllers.h"

namespace airpilot {

void AddCommonOptions(CLI::App* command, CommonOptions& options) {
  command->add_option("--config", options.config, "TOML config file");
  command
      ->add_option("--set", options.sets,
                   "override one key, e.g. --set cascade.MPC_XY_P=1.2 (repeatable)")
      ->take_all();
  command->add_flag("--json", options.json, "print one JSON object on stdout");
}

void AddControllerOptions(CLI::App* cmd, std::string& controller, std::string& checkpoint) {
  std::string help = "one of:";
  for (const ControllerInfo& c : Controllers()) {
    help += "\n  " + c.name + ": " + c.description + (c.needs_policy ? " (--checkpoint)" : "");
  }
  cmd->add_option("--controller", controller, help)->check(CLI::IsMember(ControllerNames()));
  cmd->add_option("--checkpoint", checkpoint, "a trained policy (a training run's OUT/final.ckpt)");
}

int RunGuarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ConfigError& e) {
    fmt::print(stderr, "airpilot {}: invalid configuration:\n{}\n", command, e.what());
    return kExitBadInput;
  } catch (const ModelError& e) {
    fmt::print(stderr, "airpilot {}: invalid model: {}\n", command, e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "airpilot {}: invalid argument: {}\n", command, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "airpilot {}: error: {}\n", command, e.what());
    return kExitFailure;
  }
}

}  // namespace airpilot
