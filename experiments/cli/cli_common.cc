#include "experiments/cli/cli_common.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "common/errors.h"
#include "envs/quadrotor_model.h"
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

void AddStartGoalOptions(CLI::App* cmd) {
  for (const std::string end : {"start", "goal"}) {
    cmd->add_option("--" + end)
        ->description(end + " x,y,z in m (ENU) (mission." + end + ")")
        ->delimiter(',')
        ->expected(3)
        ->type_name("FLOAT");
  }
}

namespace {

int StdoutFailure(const std::string& command, int error) {
  fmt::print(stderr, "airpilot {}: cannot write to stdout: {}\n", command,
             error ? std::strerror(error) : "write error");
  return kExitFailure;
}

// *stdout_failed: a write to stdout failed and was reported here.
int RunBody(const std::string& command, const std::function<int()>& body, bool* stdout_failed) {
  try {
    return body();
  } catch (const std::system_error& e) {
    // fmt::print throws this when a write to stdout fails on the way (long output).
    if (std::ferror(stdout)) {
      *stdout_failed = true;
      return StdoutFailure(command, e.code().value());
    }
    fmt::print(stderr, "airpilot {}: error: {}\n", command, e.what());
    return kExitFailure;
  } catch (const config::ConfigError& e) {
    fmt::print(stderr, "airpilot {}: invalid configuration:\n{}\n", command, e.what());
    return kExitBadInput;
  } catch (const ModelError& e) {
    fmt::print(stderr, "airpilot {}: invalid model: {}\n", command, e.what());
    return kExitBadInput;
  } catch (const BadInputError& e) {
    fmt::print(stderr, "airpilot {}: invalid argument: {}\n", command, e.what());
    return kExitBadInput;
  } catch (const std::logic_error& e) {
    // A broken contract inside the program (std::invalid_argument from a library included), not
    // the user's input: a bug to report.
    fmt::print(stderr, "airpilot {}: internal error: {}\n", command, e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    fmt::print(stderr, "airpilot {}: error: {}\n", command, e.what());
    return kExitFailure;
  }
}

}  // namespace

int RunGuarded(const std::string& command, const std::function<int()>& body) {
  bool stdout_failed = false;
  const int code = RunBody(command, body, &stdout_failed);
  if (stdout_failed) return code;
  // stdout is buffered: short output fails only here, at the flush. Left unchecked, a result
  // lost on the way would exit 0.
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (flushed && !std::ferror(stdout)) return code;
  return StdoutFailure(command, error);
}

CLI::Validator NonEmptyPath() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return text.empty() ? "an empty path" : ""; }, "");
}

CLI::Validator FiniteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v)) return "'" + text + "' is not a number";
        if (!std::isfinite(v)) return "value " + text + " is not finite";
        if (v < lo || v > hi) {
          return fmt::format("value {} is out of range [{}, {}]", text, lo, hi);
        }
        return "";
      },
      fmt::format("FLOAT in [{} - {}]", lo, hi));
}

}  // namespace airpilot
