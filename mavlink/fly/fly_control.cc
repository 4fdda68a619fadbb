#include "mavlink/fly/fly_control.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "envs/frames.h"

namespace airpilot::mavlink {

disturbances::Measurement MeasurementOf(const LocalPositionNed& l, const Attitude& a,
                                        const Eigen::Vector3d& origin) {
  disturbances::Measurement m;
  m.position = origin + frames::NedToEnu(Eigen::Vector3d(l.x, l.y, l.z));
  m.velocity = frames::NedToEnu(Eigen::Vector3d(l.vx, l.vy, l.vz));
  // 3-2-1: yaw about down, pitch about the new right, roll about forward.
  const Eigen::Quaterniond q_ned_frd = Eigen::AngleAxisd(a.yaw, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(a.pitch, Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(a.roll, Eigen::Vector3d::UnitX());
  m.attitude = frames::NedFrdToEnuFlu(q_ned_frd);
  m.body_rates = frames::FrdToFlu(Eigen::Vector3d(a.rollspeed, a.pitchspeed, a.yawspeed));
  return m;
}

disturbances::Measurement MeasurementOf(const Odometry& o, const Eigen::Vector3d& origin) {
  disturbances::Measurement m;
  m.position = origin + frames::NedToEnu(Eigen::Vector3d(o.x, o.y, o.z));
  m.velocity = frames::NedToEnu(Eigen::Vector3d(o.vx, o.vy, o.vz));
  m.attitude = frames::NedFrdToEnuFlu(Eigen::Quaterniond(o.q[0], o.q[1], o.q[2], o.q[3]));
  m.body_rates = frames::FrdToFlu(Eigen::Vector3d(o.rollspeed, o.pitchspeed, o.yawspeed));
  return m;
}

SetPositionTargetLocalNed SetpointMessage(const TaskSetpoint& sp, const Eigen::Vector3d& origin,
                                          uint32_t time_boot_ms, uint8_t target_system,
                                          uint8_t target_component) {
  SetPositionTargetLocalNed s;
  s.time_boot_ms = time_boot_ms;
  s.target_system = target_system;
  s.target_component = target_component;
  s.coordinate_frame = mav::kFrameLocalNed;
  s.yaw = static_cast<float>(frames::EnuYawToNed(sp.yaw));
  if (sp.position) {
    s.type_mask = mav::kMaskPositionYaw;
    const Eigen::Vector3d p = frames::EnuToNed(sp.value - origin);
    s.x = static_cast<float>(p.x());
    s.y = static_cast<float>(p.y());
    s.z = static_cast<float>(p.z());
  } else {
    s.type_mask = mav::kMaskVelocityYaw;
    const Eigen::Vector3d v = frames::EnuToNed(sp.value);
    s.vx = static_cast<float>(v.x());
    s.vy = static_cast<float>(v.y());
    s.vz = static_cast<float>(v.z());
  }
  return s;
}

double TiltDeg(const disturbances::Measurement& meas) {
  const Eigen::Matrix3d r = meas.attitude.normalized().toRotationMatrix();
  return std::acos(std::clamp(r(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
}

FlyControl::FlyControl(const TaskParams& task, const Eigen::Vector3d& target)
    : task_(task),
      modes_(TaskModes::Of(task)),
      target_(target),
      dt_(1.0 / task.agent_rate_hz),
      observation_(TaskParams::ObservationSize(modes_.observation)) {
  leg_.Configure(task_.settle_steps, task_.tolerance, dt_);
}

void FlyControl::Begin(const disturbances::Measurement& meas,
                       const Eigen::Vector3d& judged_position) {
  meas_ = meas;
  judged_position_ = judged_position;
  error_integral_.setZero();
  pe_integral_ = 0.0;
  gains_ = {};
  leg_index_ = 0;
  leg_.Begin(leg_index_, judged_position, target_);
  WriteTaskObservation(modes_.observation, target_, meas_, error_integral_, pe_integral_,
                       observation_.data());
}

TaskSetpoint FlyControl::Act(agents::Controller& controller, float* action, uint32_t& flags) {
  agents::ControllerInput input;
  input.observation = observation_.data();
  input.observation_size = static_cast<int>(observation_.size());
  input.target = target_;
  input.position = meas_.position;
  input.velocity = meas_.velocity;
  input.dt = dt_;
  controller.Act(input, action);
  return TaskActionSetpoint(task_, modes_, action, meas_, target_, error_integral_, gains_, flags);
}

bool FlyControl::Update(const disturbances::Measurement& meas,
                        const Eigen::Vector3d& judged_position, double judged_tilt_deg) {
  meas_ = meas;
  judged_position_ = judged_position;
  const bool settled = leg_.Update(judged_position, judged_tilt_deg, 0.0);
  IntegrateTaskError(target_, meas.position, dt_, task_.integral_limit, error_integral_,
                     pe_integral_);
  WriteTaskObservation(modes_.observation, target_, meas_, error_integral_, pe_integral_,
                       observation_.data());
  return settled;
}

void FlyControl::SetTarget(const Eigen::Vector3d& target) {
  target_ = target;
  leg_.Begin(++leg_index_, judged_position_, target_);
  error_integral_.setZero();
  pe_integral_ = 0.0;
  WriteTaskObservation(modes_.observation, target_, meas_, error_integral_, pe_integral_,
                       observation_.data());
}

bool FlyControl::InsideArena(const Eigen::Vector3d& p) const {
  for (int i = 0; i < 3; ++i) {
    if (!(p[i] >= task_.arena_min[i] && p[i] <= task_.arena_max[i])) return false;
  }
  return true;
}

LegMetrics FlyControl::Metrics() const {
  LegMetrics m = leg_.MetricsSoFar(false);
  m.energy_j = std::numeric_limits<double>::quiet_NaN();
  return m;
}

}  // namespace airpilot::mavlink
