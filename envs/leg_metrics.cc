#include "envs/leg_metrics.h"

#include <algorithm>
#include <stdexcept>

namespace airpilot {

void LegTracker::Configure(int settle_steps, double tolerance, double agent_dt) {
  settle_steps_ = settle_steps;
  tolerance_ = tolerance;
  dt_ = agent_dt;
  window_.assign(settle_steps, 0.0);
}

void LegTracker::Begin(int leg_index, const Eigen::Vector3d& start, const Eigen::Vector3d& target) {
  metrics_ = LegMetrics{};
  metrics_.leg_index = leg_index;
  metrics_.start = start;
  metrics_.target = target;
  metrics_.distance_m = (target - start).norm();
  direction_ = metrics_.distance_m > 0 ? Eigen::Vector3d((target - start) / metrics_.distance_m)
                                       : Eigen::Vector3d::Zero();
  steps_ = 0;
  in_tolerance_streak_ = 0;
  last_distance_ = metrics_.distance_m;
  window_count_ = 0;
  window_sum_ = 0.0;
}

bool LegTracker::Update(const Eigen::Vector3d& position, double max_tilt_deg, double energy_j) {
  ++steps_;
  const double d = (metrics_.target - position).norm();
  last_distance_ = d;
  metrics_.energy_j += energy_j;
  metrics_.max_tilt_deg = std::max(metrics_.max_tilt_deg, max_tilt_deg);
  const double past = direction_.dot(position - metrics_.target);
  if (past > 0.0) {
    metrics_.passed_target = true;
    metrics_.overshoot_m = std::max(metrics_.overshoot_m, past);
  }
  // Ring of the last settle_steps distances: the navigation error is their mean.
  const int slot = (steps_ - 1) % settle_steps_;
  if (window_count_ == settle_steps_)
    window_sum_ -= window_[slot];
  else
    ++window_count_;
  window_[slot] = d;
  window_sum_ += d;

  if (metrics_.settled) return false;
  in_tolerance_streak_ = d <= tolerance_ ? in_tolerance_streak_ + 1 : 0;
  if (in_tolerance_streak_ < settle_steps_) return false;
  // Eq. 9: Distance / (dt * (Timestep - 50)); the time of the final entry into tolerance.
  metrics_.settled = true;
  metrics_.settling_time_s = std::max(steps_ - settle_steps_, 1) * dt_;
  metrics_.effective_speed_mps = metrics_.distance_m / metrics_.settling_time_s;
  return true;
}

void LegTracker::Diverge() {
  ++steps_;
  metrics_.diverged = true;
}

void LegTracker::Write(BinaryWriter& out) const {
  out.Tag("LEGT");
  out.Scalar(settle_steps_);
  out.Scalar(tolerance_);
  out.Scalar(dt_);
  out.Field(metrics_);
  out.Field(direction_);
  out.Scalar(steps_);
  out.Scalar(in_tolerance_streak_);
  out.Scalar(last_distance_);
  out.DoubleVector(window_);
  out.Scalar(window_count_);
  out.Scalar(window_sum_);
}

void LegTracker::Read(BinaryReader& in) {
  in.Tag("LEGT");
  settle_steps_ = in.Scalar<int>("leg settle_steps");
  tolerance_ = in.Scalar<double>("leg tolerance");
  dt_ = in.Scalar<double>("leg dt");
  in.Field(metrics_, "leg metrics");
  in.Field(direction_, "leg direction");
  steps_ = in.Scalar<int>("leg steps");
  in_tolerance_streak_ = in.Scalar<int>("leg streak");
  last_distance_ = in.Scalar<double>("leg distance");
  in.DoubleVector(window_, 1 << 20, "leg window");
  window_count_ = in.Scalar<int>("leg window count");
  window_sum_ = in.Scalar<double>("leg window sum");
  if (static_cast<int>(window_.size()) != settle_steps_) {
    throw std::runtime_error("checkpoint corrupt: leg window does not match settle_steps");
  }
}

LegMetrics LegTracker::MetricsSoFar(bool crashed) const {
  LegMetrics m = metrics_;
  m.crashed = crashed;
  m.duration_s = steps_ * dt_;
  if (m.diverged) {
    m.final_error_m = m.nav_error_m = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  m.final_error_m = last_distance_;
  m.nav_error_m = window_count_ > 0 ? window_sum_ / window_count_ : last_distance_;
  return m;
}

}  // namespace airpilot
