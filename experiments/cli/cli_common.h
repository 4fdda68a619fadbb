// CLI plumbing every subcommand shares: --config/--set/--json options, and the guard that turns
// exceptions into a message on stderr and the exit code of the contract (2 bad input, 1 other).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace airpilot {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

struct CommonOptions {
  std::string config;             // --config FILE (empty: defaults)
  std::vector<std::string> sets;  // --set key=value, in order
  bool json = false;              // --json: one JSON object on stdout
};

void AddCommonOptions(CLI::App* command, CommonOptions& options);

// Runs body; bad input (BadInputError: config, model, file and flag errors) -> message +
// kExitBadInput; a broken contract (std::logic_error) -> "internal error: ..." + kExitFailure; any
// other exception -> message + kExitFailure. Then flushes stdout: output that could not be written
// (a full disk, a closed pipe) is a failure too, kExitFailure with a message naming stdout.
int RunGuarded(const std::string& command, const std::function<int()>& body);

// CLI11's Range for a number that has no config key, refusing NaN too (CLI::Range lets it
// through: NaN compares false with both ends). Flags that stand for a key are checked by the key
// instead (flag_overrides.h).
CLI::Validator FiniteRange(double lo, double hi);

// Refuses an empty value: `--out ''` names no file (and must not mean "no output").
CLI::Validator NonEmptyPath();

// --controller NAME (the controllers of `airpilot eval`) and --checkpoint FILE (a trained policy,
// for the controllers that fly one).
void AddControllerOptions(CLI::App* command, std::string& controller, std::string& checkpoint);

// --start x,y,z and --goal x,y,z (plan, mission): unbound, they stand for mission.start and
// mission.goal, whose rules check them (flag_overrides.h).
void AddStartGoalOptions(CLI::App* command);

// Each subcommand registers itself and writes its exit code to *exit_code when it runs.
void RegisterBenchCommand(CLI::App& app, int* exit_code);
void RegisterEvalCommand(CLI::App& app, int* exit_code);
void RegisterConfigCommand(CLI::App& app, int* exit_code);
void RegisterTrainCommand(CLI::App& app, int* exit_code);
void RegisterPlanCommand(CLI::App& app, int* exit_code);
void RegisterMissionCommand(CLI::App& app, int* exit_code);
void RegisterRunCommand(CLI::App& app, int* exit_code);
void RegisterWorkerCommand(CLI::App& app, int* exit_code);
void RegisterSweepCommand(CLI::App& app, int* exit_code);
void RegisterMergeCommand(CLI::App& app, int* exit_code);
void RegisterReportCommand(CLI::App& app, int* exit_code);
void RegisterMetricsCommand(CLI::App& app, int* exit_code);
void RegisterRenderCommand(CLI::App& app, int* exit_code);
void RegisterSitlCommand(CLI::App& app, int* exit_code);

}  // namespace airpilot
