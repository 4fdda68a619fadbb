// CloverVectorEnv: PPO's VectorEnvironment over the drone VecEnv; after every step it files the
// finished episodes and legs (with the mean gains each leg flew) into TrainingCurves.
#pragma once

#include <memory>

#include "agents/ppo/vector_environment.h"
#include "envs/vec_env.h"
#include "experiments/run/training_curves.h"

namespace airpilot {

class CloverVectorEnv final : public agents::VectorEnvironment {
 public:
  CloverVectorEnv(std::shared_ptr<const CloverModel> model, const EnvConfig& config,
                  TrainingCurves* curves);

  int num_envs() const override { return vec_.num_envs(); }
  int observation_size() const override { return vec_.observation_size(); }
  int action_size() const override { return vec_.action_size(); }
  void Reset() override;
  void Step(const agents::BatchMatrix& actions) override;
  const agents::BatchMatrix& observations() const override { return vec_.observations(); }
  const agents::BatchMatrix& final_observations() const override {
    return vec_.final_observations();
  }
  const Eigen::VectorXf& rewards() const override { return vec_.rewards(); }
  const std::vector<uint8_t>& terminated() const override { return vec_.terminated(); }
  const std::vector<uint8_t>& truncated() const override { return vec_.truncated(); }

  void WriteState(std::ostream& out) const;
  void ReadState(std::istream& in);
  VecEnv& vec() { return vec_; }

 private:
  VecEnv vec_;
  TrainingCurves* curves_;
  int64_t timesteps_ = 0;
  // Per env: sums of (Kp, Ki, Kd) and steps since its current leg began.
  std::vector<Eigen::Vector3d> gain_sums_;
  std::vector<int> leg_steps_;
};

}  // namespace airpilot
