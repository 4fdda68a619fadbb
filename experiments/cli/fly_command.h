// `airpilot fly` (fly_command.cc): declared apart from cli_common.h's list so that adding it
// rebuilt no other subcommand; the lead may fold it into that list.
#pragma once

#include <CLI/CLI.hpp>

namespace airpilot {

void RegisterFlyCommand(CLI::App& app, int* exit_code);

}  // namespace airpilot
