// VecEnv<E>: actions (N x A, row-major, one env per row) -> N E::Step calls (or E::StepTogether
// on fixed groups) on a persistent thread pool -> observations, rewards, terminated/truncated
// flags and infos in contiguous batch buffers; a finished env is reset at once and its final
// observation kept in final_observations. Env i is built with seed + i. As EnvPool's core: one
// batching for every env, so that no env re-implements auto-reset or seeding.
#pragma once

#include <algorithm>
#include <functional>
#include <istream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "common/binary_io.h"
#include "envs/core/env.h"
#include "envs/core/thread_pool.h"
#include "envs/core/vector_env.h"

namespace airpilot::core {

struct VecEnvOptions {
  int num_envs = 1;
  int threads = 1;
  uint64_t seed = 0;  // env i is seeded seed + i
};

// Told after every Reset and Step of a VecEnv, on the calling thread (training curves file the
// finished episodes this way): one virtual call per batch step.
class VecEnvObserver {
 public:
  virtual ~VecEnvObserver() = default;
  virtual void OnReset() = 0;
  virtual void OnStep() = 0;
};

template <Env E>
class VecEnv : public VectorEnv {
 public:
  using Info = typename E::Info;

  // Env i is E(args..., options.seed + i).
  template <typename... Args>
  explicit VecEnv(const VecEnvOptions& options, const Args&... args) : pool_(options.threads) {
    const int n = options.num_envs;
    if (n < 1) throw std::logic_error("VecEnv: num_envs must be at least 1");
    envs_.reserve(n);
    for (int i = 0; i < n; ++i) {
      envs_.push_back(std::make_unique<E>(args..., options.seed + static_cast<uint64_t>(i)));
    }
    spec_ = envs_.front()->spec();
    const int obs = spec_.observation_size;
    observations_.setZero(n, obs);
    final_observations_.setZero(n, obs);
    rewards_.setZero(n);
    terminated_.assign(n, 0);
    truncated_.assign(n, 0);
    infos_.assign(n, Info{});
    // Built once: a std::function made per Step would allocate on the hot path.
    if constexpr (StepsTogether<E>) {
      // Envs group_ i ... group_ i + group_ - 1 step together: no more per group than leaves
      // every thread a group. The groups change nothing but the time: each env computes what
      // its own Step() would, so results stay the same whatever the thread count.
      group_ = std::clamp(n / pool_.threads(), 1, static_cast<int>(E::kStepsTogether));
      step_group_ = [this](int g) {
        constexpr int kMax = E::kStepsTogether;
        const int first = g * group_;
        const int count = std::min(group_, num_envs() - first);
        E* envs[kMax];
        const float* actions[kMax];
        float* observations[kMax];
        StepResult results[kMax];
        for (int j = 0; j < count; ++j) {
          envs[j] = envs_[first + j].get();
          actions[j] = actions_->row(first + j).data();
          observations[j] = observations_.row(first + j).data();
        }
        E::StepTogether(envs, actions, observations, results, count);
        for (int j = 0; j < count; ++j) Finish(first + j, results[j]);
      };
    } else {
      step_group_ = [this](int i) {
        Finish(i, envs_[i]->Step(actions_->row(i).data(), observations_.row(i).data()));
      };
    }
  }
  VecEnv(const VecEnv&) = delete;
  VecEnv& operator=(const VecEnv&) = delete;

  const EnvSpec& spec() const override { return spec_; }
  int num_envs() const override { return static_cast<int>(envs_.size()); }
  int threads() const { return pool_.threads(); }
  // Envs that one work item of Step steps together (1 unless E has StepTogether).
  int group_size() const { return group_; }

  void Reset() override {
    pool_.ParallelFor(num_envs(), [this](int i) {
      envs_[i]->Reset(observations_.row(i).data());
      terminated_[i] = truncated_[i] = 0;
      infos_[i] = Info{};
    });
    if (observer_) observer_->OnReset();
  }

  void Step(const BatchMatrix& actions) override {
    if (actions.rows() != num_envs() || actions.cols() != spec_.action_size) {
      throw std::logic_error("VecEnv::Step: actions must be num_envs x action_size");
    }
    actions_ = &actions;
    pool_.ParallelFor((num_envs() + group_ - 1) / group_, step_group_);
    actions_ = nullptr;
    if (observer_) observer_->OnStep();
  }

  const BatchMatrix& observations() const override { return observations_; }
  const BatchMatrix& final_observations() const override { return final_observations_; }
  const Eigen::VectorXf& rewards() const override { return rewards_; }
  const std::vector<uint8_t>& terminated() const override { return terminated_; }
  const std::vector<uint8_t>& truncated() const override { return truncated_; }
  const std::vector<Info>& infos() const { return infos_; }

  E& env(int i) { return *envs_[i]; }
  const E& env(int i) const { return *envs_[i]; }
  // Rewrites row i of the observations from env i's state (after a test or replay set it).
  void WriteObservation(int i) { envs_[i]->WriteObservation(observations_.row(i).data()); }

  // Not owned; nullptr for none.
  void set_observer(VecEnvObserver* observer) { observer_ = observer; }

  // VectorEnv's state I/O over each env's own: a tag, the shape, every env's WriteState, then
  // the batch buffers. ReadState refuses another number of envs or observation size.
  void WriteState(std::ostream& stream) const override {
    BinaryWriter out(stream);
    out.Tag("VENV");
    out.Scalar<int64_t>(num_envs());
    out.Scalar<int64_t>(spec_.observation_size);
    for (const auto& env : envs_) env->WriteState(stream);
    out.Bytes(observations_.data(), sizeof(float) * observations_.size());
    out.Bytes(final_observations_.data(), sizeof(float) * final_observations_.size());
    out.Bytes(rewards_.data(), sizeof(float) * rewards_.size());
    out.ByteVector(terminated_);
    out.ByteVector(truncated_);
  }
  void ReadState(std::istream& stream) override {
    BinaryReader in(stream);
    in.Tag("VENV");
    if (in.Scalar<int64_t>("num_envs") != num_envs() ||
        in.Scalar<int64_t>("observation size") != spec_.observation_size) {
      throw std::runtime_error("checkpoint does not match: another number of envs or observation");
    }
    for (const auto& env : envs_) env->ReadState(stream);
    in.Bytes(observations_.data(), sizeof(float) * observations_.size(), "observations");
    in.Bytes(final_observations_.data(), sizeof(float) * final_observations_.size(),
             "final observations");
    in.Bytes(rewards_.data(), sizeof(float) * rewards_.size(), "rewards");
    in.ByteVector(terminated_, terminated_.size(), "terminated");
    in.ByteVector(truncated_, truncated_.size(), "truncated");
    for (int i = 0; i < num_envs(); ++i) infos_[i] = envs_[i]->info();
  }

 private:
  // After env i's step: its reward, flags and info into the batch; reset if the episode ended.
  void Finish(int i, const StepResult& r) {
    E& env = *envs_[i];
    rewards_[i] = static_cast<float>(r.reward);
    terminated_[i] = r.terminated;
    truncated_[i] = r.truncated;
    infos_[i] = env.info();  // before the reset clears it
    if (r.terminated || r.truncated) {
      final_observations_.row(i) = observations_.row(i);
      env.Reset(observations_.row(i).data());
    }
  }

  std::vector<std::unique_ptr<E>> envs_;
  EnvSpec spec_;
  ThreadPool pool_;
  BatchMatrix observations_, final_observations_;
  Eigen::VectorXf rewards_;
  std::vector<uint8_t> terminated_, truncated_;
  std::vector<Info> infos_;
  const BatchMatrix* actions_ = nullptr;
  int group_ = 1;                        // envs per work item of Step
  std::function<void(int)> step_group_;  // steps work item g: envs group_ g onwards
  VecEnvObserver* observer_ = nullptr;
};

}  // namespace airpilot::core
