// `airpilot config`: --config + --set -> the resolved configuration printed as TOML (or the
// parameter reference as markdown: docs/configuration.md's table, every section a command reads,
// plan's and mission's [planner] and [mission] included).
#include <fmt/format.h>

#include <memory>

#include "experiments/cli/cli_common.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/markdown_writer.h"
#include "experiments/config/toml_writer.h"
#include "experiments/run/mission.h"

namespace airpilot {
namespace {
struct ConfigOptions {
  CommonOptions common;
  bool markdown = false;
};
}  // namespace

void RegisterConfigCommand(CLI::App& app, int* exit_code) {
  // Owned by the callback, so the option targets live as long as the app.
  auto options = std::make_shared<ConfigOptions>();
  CLI::App* cmd = app.add_subcommand("config", "print the resolved configuration as TOML");
  AddCommonOptions(cmd, options->common);
  cmd->add_flag("--markdown", options->markdown,
                "print the parameter reference as markdown (with plan's and mission's [planner] "
                "and [mission])");
  cmd->callback([options, exit_code] {
    *exit_code = RunGuarded("config", [&] {
      if (options->markdown) {
        MissionConfig config;
        std::vector<config::Section> sections = MissionSections(config);
        config::LoadConfig(options->common.config, options->common.sets, sections);
        fmt::print("{}", config::ToMarkdown(sections));
        return kExitOk;
      }
      // A run's config: [planner] and [mission] belong to plan and mission, which add them.
      RunConfig config = ReadRunConfig(options->common.config, options->common.sets);
      std::vector<config::Section> sections = RunSections(config);
      fmt::print("{}", config::ToToml(sections));
      return kExitOk;
    });
  });
}

}  // namespace airpilot
