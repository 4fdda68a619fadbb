// CurvesRecorder: told after every step of a DroneVecEnv, it files the finished episodes and
// legs (with the mean gains each leg flew, read from the env's state) into TrainingCurves.
// An observer of the generic VecEnv: PPO steps the VecEnv itself, as it steps any env.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "envs/drone_vec_env.h"
#include "experiments/run/training_curves.h"

namespace airpilot {

class CurvesRecorder final : public core::VecEnvObserver {
 public:
  // Registers itself as vec's observer; `vec` and `curves` (nullptr: count only) must outlive it.
  CurvesRecorder(DroneVecEnv& vec, TrainingCurves* curves);
  ~CurvesRecorder() override;
  CurvesRecorder(const CurvesRecorder&) = delete;
  CurvesRecorder& operator=(const CurvesRecorder&) = delete;

  void OnReset() override;
  void OnStep() override;

  // The recorder's running sums, written after the VecEnv's state in a checkpoint.
  void WriteState(std::ostream& out) const;
  void ReadState(std::istream& in);

 private:
  DroneVecEnv& vec_;
  TrainingCurves* curves_;
  int64_t timesteps_ = 0;
  // Per env: sums of (Kp, Ki, Kd) and steps since its current leg began.
  std::vector<Eigen::Vector3d> gain_sums_;
  std::vector<int> leg_steps_;
};

}  // namespace airpilot
