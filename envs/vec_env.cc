#include "envs/vec_env.h"

#include <stdexcept>

namespace airpilot {

VecEnv::VecEnv(std::shared_ptr<const CloverModel> model, const EnvConfig& config)
    : pool_(config.vec_env.threads) {
  const int n = config.vec_env.num_envs;
  envs_.reserve(n);
  for (int i = 0; i < n; ++i) {
    envs_.push_back(
        std::make_unique<CloverEnv>(model, config, static_cast<uint64_t>(config.vec_env.seed) + i));
  }
  const int obs = envs_.front()->observation_size();
  observations_.setZero(n, obs);
  final_observations_.setZero(n, obs);
  rewards_.setZero(n);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  infos_.assign(n, StepInfo{});
  // Built once: a std::function made per Step would allocate on the hot path.
  step_one_ = [this](int i) {
    CloverEnv& env = *envs_[i];
    float* obs = observations_.row(i).data();
    const StepResult r = env.Step(actions_->row(i).data(), obs);
    rewards_[i] = static_cast<float>(r.reward);
    terminated_[i] = r.terminated;
    truncated_[i] = r.truncated;
    infos_[i] = env.info();
    if (r.terminated || r.truncated) {
      final_observations_.row(i) = observations_.row(i);
      env.Reset(obs);
    }
  };
}

void VecEnv::Reset() {
  pool_.ParallelFor(num_envs(), [this](int i) {
    envs_[i]->Reset(observations_.row(i).data());
    terminated_[i] = truncated_[i] = 0;
    infos_[i] = StepInfo{};
  });
}

void VecEnv::Step(const BatchMatrix& actions) {
  if (actions.rows() != num_envs() || actions.cols() != action_size()) {
    throw std::invalid_argument("VecEnv::Step: actions must be num_envs x action_size");
  }
  actions_ = &actions;
  pool_.ParallelFor(num_envs(), step_one_);
  actions_ = nullptr;
}

}  // namespace airpilot
