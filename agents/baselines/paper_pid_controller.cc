#include "agents/baselines/paper_pid_controller.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/errors.h"

namespace airpilot::agents {

PaperPidController::PaperPidController(const PidGains& gains, double integral_limit)
    : gains_(gains), integral_limit_(integral_limit) {
  const double values[] = {gains.kp, gains.ki, gains.kd, integral_limit};
  const char* names[] = {"kp", "ki", "kd", "integral_limit"};
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(values[i]) || values[i] < 0.0) {
      throw BadInputError(std::string("paper-pid ") + names[i] + " = " + std::to_string(values[i]) +
                          ": must be finite and >= 0");
    }
  }
}

void PaperPidController::Act(const ControllerInput& input, float* action) {
  // A new target starts a new leg: the integral restarts, as the env's own does at a leg change
  // (a moving reference is one leg: its integral runs on).
  if (!input.moving_target && input.target != last_target_) {
    integral_.setZero();
    last_target_ = input.target;
  }
  const Eigen::Vector3d error = input.target - input.position;
  // Rectangle rule over the agent step, before use: the integral includes the current error.
  integral_ += error * input.dt;
  if (integral_limit_ > 0.0 && integral_.norm() > integral_limit_) {
    integral_ *= integral_limit_ / integral_.norm();
  }
  // de/dt = -velocity for a fixed target: no finite-difference noise.
  const Eigen::Vector3d v = PidLaw<Eigen::Vector3d>(gains_, error, -input.velocity, integral_);
  for (int i = 0; i < 3; ++i) action[i] = static_cast<float>(v[i]);
}

}  // namespace airpilot::agents
