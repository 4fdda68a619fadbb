// "paper-pid": the paper's Eq. 5 PID on the position-error vector at fixed gains, as the PID the
// paper's Fig. 11/12 fly: target + measured position and velocity -> error, its rate and its
// integral -> velocity setpoint (m/s, ENU), with no Eq. 7 normalisation (PX4's MPC_*_VEL_MAX
// limits it) and, by default, no anti-windup limit on the integral.
#pragma once

#include <Eigen/Core>

#include "agents/baselines/controller.h"
#include "common/errors.h"
#include "common/pid_gains.h"

namespace airpilot::agents {

class PaperPidController : public Controller {
 public:
  // integral_limit: magnitude limit of the error integral (m s); 0 = unlimited. Negative or
  // non-finite gains or limit are BadInputError.
  PaperPidController(const PidGains& gains, double integral_limit);
  std::string name() const override { return "paper-pid"; }
  std::string action_mode() const override { return "velocity_mps"; }
  void Act(const ControllerInput& input, float* action) override;

 private:
  PidGains gains_;
  double integral_limit_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_target_ = Eigen::Vector3d::Constant(NAN);
};

}  // namespace airpilot::agents
