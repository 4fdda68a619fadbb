// The env's agent step on a PX4 vehicle's telemetry (the core of `airpilot fly`, no I/O):
// LOCAL_POSITION_NED + ATTITUDE (NED/FRD, from the local frame's origin) -> the measurement
// (ENU/FLU in the arena, envs/frames.h) -> the task's observation (envs/task_agent_io.h, the code
// the env runs) -> the controller -> the task's setpoint -> SET_POSITION_TARGET_LOCAL_NED
// (MAV_FRAME_LOCAL_NED; velocity + yaw, or position + yaw); after each agent period the leg's
// metrics (LegTracker, as the env keeps them) and the error integrals.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "agents/baselines/controller.h"
#include "envs/disturbances/sensor_model.h"
#include "envs/leg_metrics.h"
#include "envs/task_agent_io.h"
#include "envs/task_params.h"
#include "mavlink/messages.h"

namespace airpilot::mavlink {

// The measurement of a telemetry pair: position and velocity from LOCAL_POSITION_NED, attitude
// from ATTITUDE's Euler angles (3-2-1, body FRD -> NED), rates from ATTITUDE; `origin` is where
// the local frame's origin (PX4's EKF origin) lies in the arena (ENU m).
disturbances::Measurement MeasurementOf(const LocalPositionNed& position, const Attitude& attitude,
                                        const Eigen::Vector3d& origin);
// The state an ODOMETRY gives (NED / body FRD, as MAV_FRAME_LOCAL_NED / MAV_FRAME_BODY_FRD), in
// the env's frames; `origin` as above.
disturbances::Measurement MeasurementOf(const Odometry& odometry, const Eigen::Vector3d& origin);
// The setpoint as PX4 takes it, to target_system / target_component.
SetPositionTargetLocalNed SetpointMessage(const TaskSetpoint& sp, const Eigen::Vector3d& origin,
                                          uint32_t time_boot_ms, uint8_t target_system,
                                          uint8_t target_component);
// Tilt from the vertical [deg] of a measurement's attitude (as Drone::tilt_deg).
double TiltDeg(const disturbances::Measurement& meas);

class FlyControl {
 public:
  FlyControl(const TaskParams& task, const Eigen::Vector3d& target);

  // The leg begins at `meas` (the env's Reset: integrals zero, its first observation).
  // The leg's metrics judge `judged_position` (a ground truth: mocap), the observation `meas`.
  void Begin(const disturbances::Measurement& meas) { Begin(meas, meas.position); }
  void Begin(const disturbances::Measurement& meas, const Eigen::Vector3d& judged_position);
  // The controller's action on the current observation -> the setpoint; the action into
  // `action` (kActionSize values), kActionInvalid / kActionClipped into `flags`.
  TaskSetpoint Act(agents::Controller& controller, float* action, uint32_t& flags);
  // One agent period later, at `meas`: the leg's bookkeeping (true on the step it settles), the
  // integrals and the next observation, in the env's order.
  // The leg's bookkeeping on `judged_position` and `judged_tilt_deg` (the period's largest tilt)
  // where a ground truth gives them, else on `meas` itself.
  bool Update(const disturbances::Measurement& meas) {
    return Update(meas, meas.position, TiltDeg(meas));
  }
  bool Update(const disturbances::Measurement& meas, const Eigen::Vector3d& judged_position,
              double judged_tilt_deg);
  // A new leg toward `target` from the current measurement, its integrals zero, and its
  // observation (the env's SetTarget: what a mission does at each next waypoint).
  void SetTarget(const Eigen::Vector3d& target);

  bool InsideArena(const Eigen::Vector3d& p) const;  // the arena, faces included
  const std::vector<float>& observation() const { return observation_; }
  const disturbances::Measurement& measurement() const { return meas_; }
  const PidGains& gains() const { return gains_; }
  const Eigen::Vector3d& error_integral() const { return error_integral_; }
  double pe_integral() const { return pe_integral_; }
  const Eigen::Vector3d& target() const { return target_; }
  int steps() const { return leg_.steps(); }  // of the current leg
  double agent_dt() const { return dt_; }
  // The leg so far; energy is not measured over MAVLink (NaN).
  LegMetrics Metrics() const;

 private:
  TaskParams task_;
  TaskModes modes_;
  Eigen::Vector3d target_;
  double dt_;
  LegTracker leg_;
  int leg_index_ = 0;
  disturbances::Measurement meas_;
  Eigen::Vector3d judged_position_ = Eigen::Vector3d::Zero();  // where the leg's metrics are
  Eigen::Vector3d error_integral_ = Eigen::Vector3d::Zero();
  double pe_integral_ = 0.0;
  PidGains gains_;
  std::vector<float> observation_;
};

}  // namespace airpilot::mavlink
