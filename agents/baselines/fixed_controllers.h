// The two fixed controllers: PX4's own position controller fed the target (position mode), and
// the paper's Eq. 5 velocity law with constant gains (gains mode, the env applies Eq. 6/7).
#pragma once

#include "agents/baselines/controller.h"
#include "common/errors.h"
#include "common/pid_gains.h"

namespace airpilot::agents {

// "px4-default": the stock PX4 position controller with its MPC_ gains, given the target.
class Px4DefaultController : public Controller {
 public:
  std::string name() const override { return "px4-default"; }
  std::string action_mode() const override { return "position"; }
  void Act(const ControllerInput& input, float* action) override {
    for (int i = 0; i < 3; ++i) action[i] = static_cast<float>(input.target[i]);
  }
};

// "fixed-pid": constant (Kp, Ki, Kd) through the same Eq. 6/7 law the AirPilot policy drives.
class FixedPidController : public Controller {
 public:
  // `bounds` are the env's gains-mode box (TaskParams::gain_bounds): the gains are expressed as
  // the action that maps to them; outside the box is BadInputError.
  FixedPidController(const PidGains& gains, const PidGainBounds& bounds);
  std::string name() const override { return "fixed-pid"; }
  std::string action_mode() const override { return "gains"; }
  void Act(const ControllerInput& input, float* action) override;

 private:
  float action_[3];
};

}  // namespace airpilot::agents
