#include "experiments/config/controllers.h"

#include <stdexcept>

#include "common/errors.h"

namespace airpilot {

const std::vector<ControllerInfo>& Controllers() {
  static const std::vector<ControllerInfo> table = {
      {"px4-default", false, "position", ControllerBuild::kPx4Default,
       "the stock PX4 position controller, default MPC_ gains"},
      {"fixed-pid", false, "gains", ControllerBuild::kFixedPid,
       "the paper's PID velocity law with constant baselines.kp/ki/kd"},
      {"tuned-pid", false, "gains", ControllerBuild::kTunedPid,
       "fixed-pid with gains tuned first by a cross-entropy search"},
      {"paper-pid", false, "velocity_mps", ControllerBuild::kPaperPid,
       "the paper's Eq. 5 PID at baselines.paper_pid gains: no Eq. 7, no anti-windup"},
      {"airpilot", true, "gains", ControllerBuild::kPolicy,
       "the PPO policy choosing (Kp, Ki, Kd) each agent step"},
      {"steady-state", true, "gains", ControllerBuild::kSteadyState,
       "the gains the airpilot policy settles to, held constant"},
      {"pure-drl", true, "velocity", ControllerBuild::kPolicy,
       "a PPO policy giving velocity setpoints directly"},
  };
  return table;
}

const ControllerInfo* LookupController(std::string_view name) {
  for (const ControllerInfo& c : Controllers()) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

const ControllerInfo& FindController(std::string_view name) {
  if (const ControllerInfo* c = LookupController(name)) return *c;
  std::string known;
  for (const ControllerInfo& c : Controllers()) known += (known.empty() ? "" : ", ") + c.name;
  throw BadInputError("unknown controller '" + std::string(name) + "' (one of: " + known + ")");
}

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  for (const ControllerInfo& c : Controllers()) names.push_back(c.name);
  return names;
}

std::vector<std::string> ControllerNames(bool with_policy) {
  std::vector<std::string> names;
  for (const ControllerInfo& c : Controllers()) {
    if (c.needs_policy == with_policy) names.push_back(c.name);
  }
  return names;
}

std::string JoinNames(const std::vector<std::string>& names, std::string_view last) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? std::string(last) : std::string(", ");
    text += names[i];
  }
  return text;
}

}  // namespace airpilot
