// The airpilot command: parses the subcommand and its flags, runs it, returns its exit code.
#include <mujoco/mujoco.h>

#include <CLI/CLI.hpp>

#include "envs/mujoco_errors.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/fly_command.h"

int main(int argc, char** argv) {
  CLI::App app{"airpilot: a C++ gym for learned drone control (the AirPilot paper on MuJoCo)"};
  app.require_subcommand(1);
  // MuJoCo's errors become exceptions (exit 1 with the message, via RunGuarded), never its
  // "Press Enter to exit ..." on stdin; warnings go to stderr (envs/mujoco_errors.h).
  mju_user_error = airpilot::ThrowMuJoCoError;
  mju_user_warning = airpilot::PrintMuJoCoWarning;
  int exit_code = airpilot::kExitOk;
  airpilot::RegisterBenchCommand(app, &exit_code);
  airpilot::RegisterEvalCommand(app, &exit_code);
  airpilot::RegisterConfigCommand(app, &exit_code);
  airpilot::RegisterTrainCommand(app, &exit_code);
  airpilot::RegisterPlanCommand(app, &exit_code);
  airpilot::RegisterMissionCommand(app, &exit_code);
  airpilot::RegisterRunCommand(app, &exit_code);
  airpilot::RegisterWorkerCommand(app, &exit_code);
  airpilot::RegisterSweepCommand(app, &exit_code);
  airpilot::RegisterMergeCommand(app, &exit_code);
  airpilot::RegisterReportCommand(app, &exit_code);
  airpilot::RegisterMetricsCommand(app, &exit_code);
  airpilot::RegisterRenderCommand(app, &exit_code);
  airpilot::RegisterSitlCommand(app, &exit_code);
  airpilot::RegisterFlyCommand(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return airpilot::kExitBadInput;
  }
  return exit_code;
}
