#include "agents/baselines/fixed_controllers.h"

#include <stdexcept>
#include <string>

#include "common/errors.h"

namespace airpilot::agents {
namespace {

float ToAction(double value, double lo, double hi, const char* name) {
  if (value < lo || value > hi) {
    throw BadInputError(std::string(name) + " = " + std::to_string(value) +
                        " is outside the env's range [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
  }
  return hi > lo ? static_cast<float>(2.0 * (value - lo) / (hi - lo) - 1.0) : 0.0f;
}

}  // namespace

FixedPidController::FixedPidController(const PidGains& g, const PidGainBounds& b) {
  action_[0] = ToAction(g.kp, b.min.kp, b.max.kp, "kp");
  action_[1] = ToAction(g.ki, b.min.ki, b.max.ki, "ki");
  action_[2] = ToAction(g.kd, b.min.kd, b.max.kd, "kd");
}

void FixedPidController::Act(const ControllerInput&, float* action) {
  for (int i = 0; i < 3; ++i) action[i] = action_[i];
}

}  // namespace airpilot::agents
