// VecEnv: actions (N x A, row-major, one env per row) -> N CloverEnv steps on a persistent thread
// pool -> observations, rewards, terminated/truncated flags and infos in contiguous batch
// buffers; a finished env is reset at once and its final observation kept in final_observations.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

#include "envs/clover_env.h"
#include "envs/thread_pool.h"

namespace airpilot {

using BatchMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class VecEnv {
 public:
  // Env i is seeded config.vec_env.seed + i; threads from config.vec_env.threads.
  VecEnv(std::shared_ptr<const CloverModel> model, const EnvConfig& config);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int observation_size() const { return observations_.cols(); }
  int action_size() const { return CloverEnv::action_size(); }
  int threads() const { return pool_.threads(); }

  void Reset();                           // resets every env
  void Step(const BatchMatrix& actions);  // N x action_size

  const BatchMatrix& observations() const { return observations_; }
  const BatchMatrix& final_observations() const { return final_observations_; }
  const Eigen::VectorXf& rewards() const { return rewards_; }
  const std::vector<uint8_t>& terminated() const { return terminated_; }
  const std::vector<uint8_t>& truncated() const { return truncated_; }
  const std::vector<StepInfo>& infos() const { return infos_; }
  // Every env's state and the batch buffers, for checkpoints (envs/env_state_io.cc).
  void WriteState(std::ostream& out) const;
  void ReadState(std::istream& in);

  CloverEnv& env(int i) { return *envs_[i]; }
  const CloverEnv& env(int i) const { return *envs_[i]; }

 private:
  std::vector<std::unique_ptr<CloverEnv>> envs_;
  ThreadPool pool_;
  BatchMatrix observations_, final_observations_;
  Eigen::VectorXf rewards_;
  std::vector<uint8_t> terminated_, truncated_;
  std::vector<StepInfo> infos_;
  const BatchMatrix* actions_ = nullptr;
  std::function<void(int)> step_one_;
};

}  // namespace airpilot
