#include "experiments/run/curves_recorder.h"

#include <istream>
#include <ostream>

#include "common/binary_io.h"

namespace airpilot {

CurvesRecorder::CurvesRecorder(DroneVecEnv& vec, TrainingCurves* curves)
    : vec_(vec),
      curves_(curves),
      gain_sums_(vec.num_envs(), Eigen::Vector3d::Zero()),
      leg_steps_(vec.num_envs(), 0) {
  vec_.set_observer(this);
}

CurvesRecorder::~CurvesRecorder() { vec_.set_observer(nullptr); }

void CurvesRecorder::OnReset() {
  for (auto& g : gain_sums_) g.setZero();
  std::fill(leg_steps_.begin(), leg_steps_.end(), 0);
}

void CurvesRecorder::OnStep() {
  timesteps_ += vec_.num_envs();
  for (int i = 0; i < vec_.num_envs(); ++i) {
    const StepInfo& info = vec_.infos()[i];
    // The gains the step flew. After a finished episode the env has been reset (its gains
    // cleared), so a done step's gains are not added: the leg's mean is over its earlier steps.
    const PidGains& g = vec_.env(i).task_state().gains;
    const bool done = vec_.terminated()[i] || vec_.truncated()[i];
    if (!done) gain_sums_[i] += Eigen::Vector3d(g.kp, g.ki, g.kd);
    ++leg_steps_[i];
    if (info.flags & kLegDone) {
      LegRecord r;
      r.timestep = timesteps_;
      r.env = i;
      r.leg = info.leg;
      const double n = std::max(1, leg_steps_[i] - (done ? 1 : 0));
      r.mean_kp = gain_sums_[i].x() / n;
      r.mean_ki = gain_sums_[i].y() / n;
      r.mean_kd = gain_sums_[i].z() / n;
      if (curves_) curves_->legs.push_back(r);
      gain_sums_[i].setZero();
      leg_steps_[i] = 0;
    }
    if (done) {
      if (curves_) {
        curves_->episodes.push_back({timesteps_, i, info.episode_return, info.episode_length});
      }
      gain_sums_[i].setZero();
      leg_steps_[i] = 0;
    }
  }
}

void CurvesRecorder::WriteState(std::ostream& stream) const {
  BinaryWriter out(stream);
  out.Tag("CVEN");
  out.Scalar(timesteps_);
  for (size_t i = 0; i < gain_sums_.size(); ++i) {
    out.Field(gain_sums_[i]);
    out.Scalar(leg_steps_[i]);
  }
}

void CurvesRecorder::ReadState(std::istream& stream) {
  BinaryReader in(stream);
  in.Tag("CVEN");
  timesteps_ = in.Scalar<int64_t>("adapter timesteps");
  for (size_t i = 0; i < gain_sums_.size(); ++i) {
    in.Field(gain_sums_[i], "adapter gains");
    leg_steps_[i] = in.Scalar<int>("adapter leg steps");
  }
}

}  // namespace airpilot
