#include "envs/task_agent_io.h"

#include <algorithm>
#include <cmath>

#include "envs/airpilot_task.h"

namespace airpilot {

TaskModes TaskModes::Of(const TaskParams& task) {
  TaskModes m;
  m.observation = task.ObservationSetKind();
  m.action = task.ActionModeKind();
  m.use_tanh = task.ActionSquashKind() == ActionSquash::kTanh;
  m.velocity_norm = task.VelocityNormKind();
  return m;
}

TaskSetpoint TaskActionSetpoint(const TaskParams& task, const TaskModes& modes, const float* action,
                                const disturbances::Measurement& meas,
                                const Eigen::Vector3d& target,
                                const Eigen::Vector3d& error_integral, PidGains& gains,
                                uint32_t& flags) {
  double a[3];
  for (int i = 0; i < 3; ++i) {
    a[i] = action[i];
    if (!std::isfinite(a[i])) {
      flags |= kActionInvalid;
      // A non-finite gain means mid-range; a non-finite setpoint means "hold where we are".
      a[i] = modes.action == ActionMode::kPosition ? meas.position[i] : 0.0;
    }
  }
  TaskSetpoint sp;
  sp.yaw = task.yaw;
  if (modes.action == ActionMode::kPosition) {
    sp.position = true;
    for (int i = 0; i < 3; ++i) {
      sp.value[i] = std::clamp(a[i], task.arena_min[i], task.arena_max[i]);
      if (sp.value[i] != a[i]) flags |= kActionClipped;
    }
    return sp;
  }
  if (modes.action == ActionMode::kVelocityMps) {
    sp.value = Eigen::Vector3d(a[0], a[1], a[2]);
    return sp;
  }
  for (int i = 0; i < 3; ++i) {
    const double squashed = SquashAction(a[i], modes.use_tanh);
    if (!modes.use_tanh && squashed != a[i]) flags |= kActionClipped;
    a[i] = squashed;
  }
  if (modes.action == ActionMode::kGains) {
    gains = {ScaleToRange(a[0], task.kp_min, task.kp_max),
             ScaleToRange(a[1], task.ki_min, task.ki_max),
             ScaleToRange(a[2], task.kd_min, task.kd_max)};
    const Eigen::Vector3d error = target - meas.position;
    sp.value = GainLawVelocity(gains, error, -meas.velocity, error_integral, task.velocity_limit,
                               modes.velocity_norm);
  } else {
    sp.value = Eigen::Vector3d(a[0], a[1], a[2]) * task.velocity_limit;
  }
  return sp;
}

void WriteTaskObservation(ObservationSet set, const Eigen::Vector3d& target,
                          const disturbances::Measurement& meas,
                          const Eigen::Vector3d& error_integral, double pe_integral,
                          float* observation) {
  const Eigen::Vector3d error = target - meas.position;
  const double pe = error.norm();
  const int n = TaskParams::ObservationSize(set);
  if (set == ObservationSet::kPaper) {
    // d|e|/dt = e . de/dt / |e| with de/dt = -v for a fixed target: no finite difference noise.
    const double pe_rate = pe > 1e-9 ? -error.dot(meas.velocity) / pe : 0.0;
    observation[0] = static_cast<float>(pe);
    observation[1] = static_cast<float>(pe_rate);
    observation[2] = static_cast<float>(pe_integral);
  } else {
    const Eigen::Vector3d body_z = meas.attitude.normalized() * Eigen::Vector3d::UnitZ();
    for (int i = 0; i < 3; ++i) {
      observation[i] = static_cast<float>(error[i]);
      observation[3 + i] = static_cast<float>(-meas.velocity[i]);
      observation[6 + i] = static_cast<float>(error_integral[i]);
      observation[9 + i] = static_cast<float>(body_z[i]);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(observation[i])) observation[i] = 0.0f;
  }
}

void IntegrateTaskError(const Eigen::Vector3d& target, const Eigen::Vector3d& measured_position,
                        double dt, double integral_limit, Eigen::Vector3d& error_integral,
                        double& pe_integral) {
  const Eigen::Vector3d error = target - measured_position;
  error_integral += error * dt;
  pe_integral += error.norm() * dt;
  if (integral_limit <= 0.0) return;  // unlimited: the integrals wind up as the paper's Eq. 5 does
  const double norm = error_integral.norm();
  if (norm > integral_limit) error_integral *= integral_limit / norm;
  pe_integral = std::min(pe_integral, integral_limit);
}

}  // namespace airpilot
