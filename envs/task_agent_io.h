// The AirPilot task's agent interface as functions of their inputs only: a measurement -> the
// observation; an action -> the drone's setpoint; a measurement -> the error integral. The env
// (AirPilotTask) and `airpilot fly` (mavlink/fly/) both call them, so a policy sees the same
// numbers in the gym and on a PX4 vehicle (ENU / FLU, SI, as everything above the cascade).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/pid_gains.h"
#include "envs/disturbances/sensor_model.h"
#include "envs/gain_law.h"
#include "envs/task_params.h"

namespace airpilot {

// The task's modes, parsed once from TaskParams (never strings compared per step).
struct TaskModes {
  ObservationSet observation = ObservationSet::kPaper;
  ActionMode action = ActionMode::kGains;
  bool use_tanh = false;
  VelocityNorm velocity_norm = VelocityNorm::kVector;
  static TaskModes Of(const TaskParams& task);
};

// What an action asks the drone to fly: a velocity (m/s) or a position (m), ENU, and a yaw
// (rad, ENU).
struct TaskSetpoint {
  bool position = false;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

// The action (TaskParams::kActionSize values, unbounded) -> the setpoint, as AirPilotTask
// applies it: a non-finite component becomes mid-range (gains) or "hold" (0 velocity, the
// measured position); clipping and tanh per task.action_squash. Sets kActionClipped /
// kActionInvalid (airpilot_task.h) in `flags`; in gains mode writes the gains used to `gains`.
TaskSetpoint TaskActionSetpoint(const TaskParams& task, const TaskModes& modes, const float* action,
                                const disturbances::Measurement& meas,
                                const Eigen::Vector3d& target,
                                const Eigen::Vector3d& error_integral, PidGains& gains,
                                uint32_t& flags);

// The observation (TaskParams::ObservationSize(modes.observation) values) of `meas` for a leg
// to `target`, with the integrals so far; non-finite entries written as 0.
void WriteTaskObservation(ObservationSet set, const Eigen::Vector3d& target,
                          const disturbances::Measurement& meas,
                          const Eigen::Vector3d& error_integral, double pe_integral,
                          float* observation);

// One agent step (dt) of the error integrals at `measured_position`, limited by
// task.integral_limit (0: unlimited).
void IntegrateTaskError(const Eigen::Vector3d& target, const Eigen::Vector3d& measured_position,
                        double dt, double integral_limit, Eigen::Vector3d& error_integral,
                        double& pe_integral);

}  // namespace airpilot
