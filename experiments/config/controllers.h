// Controllers: the one table of the controllers a run or `airpilot eval` can fly (name, whether it
// flies a trained policy, the env action mode it flies and trains in, how it is built, a line of
// description). The CLI's allowed values, [run] controller's validation, sweeps, the run executor
// and the controller factories all read it; docs/baselines.md describes each one at length.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/errors.h"

namespace airpilot {

// How a controller is built: MakeBaseline (experiments/run/baselines.h) builds the first four,
// MakePolicyBaseline (experiments/run/policy_baselines.h) the policy ones.
enum class ControllerBuild {
  kPx4Default,   // the stock PX4 position controller
  kFixedPid,     // a PID at baselines.kp/ki/kd
  kTunedPid,     // a PID at gains tuned first from baselines.kp/ki/kd
  kPaperPid,     // the paper's Eq. 5 PID at baselines.paper_pid
  kPolicy,       // the trained policy itself
  kSteadyState,  // the gains the policy settles to, held constant
};

struct ControllerInfo {
  std::string name;
  bool needs_policy = false;  // trains a PPO policy in a run; needs --checkpoint in eval
  std::string action_mode;    // task.action_mode it flies (and trains, if it needs a policy)
  ControllerBuild build = ControllerBuild::kPx4Default;
  std::string description;

  // Flies (or starts its tuning from) baselines.kp/ki/kd, which must lie in the env's gain range.
  bool flies_baseline_gains() const {
    return build == ControllerBuild::kFixedPid || build == ControllerBuild::kTunedPid;
  }
};

// In the order of docs/baselines.md: the fixed controllers, then the policy ones.
const std::vector<ControllerInfo>& Controllers();

// The entry named `name`; throws BadInputError naming the known ones otherwise.
const ControllerInfo& FindController(std::string_view name);
// The entry named `name`, or nullptr.
const ControllerInfo* LookupController(std::string_view name);

std::vector<std::string> ControllerNames();
// The names of the controllers with needs_policy == with_policy, in the table's order.
std::vector<std::string> ControllerNames(bool with_policy);

// "a, b and c" (or "a, b or c" with last = " or "), for help texts and docs.
std::string JoinNames(const std::vector<std::string>& names, std::string_view last = " and ");

}  // namespace airpilot
