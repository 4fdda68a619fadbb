// PpoTrainer: VectorEnv steps -> RolloutBuffer (n_steps x n_envs) -> GAE -> n_epochs of
// shuffled minibatches (PPO loss, gradient-norm clip, Adam) -> a better actor-critic; repeated
// by Learn until a step budget, with a callback after every update. Stable-Baselines3's PPO in
// float on Eigen, single-threaded, so that one seed gives one policy bit for bit.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <istream>
#include <ostream>
#include <vector>

#include "agents/nn/adam.h"
#include "agents/ppo/actor_critic.h"
#include "agents/ppo/ppo_loss.h"
#include "agents/ppo/ppo_params.h"
#include "agents/ppo/rollout_buffer.h"
#include "agents/ppo/running_mean_std.h"
#include "common/errors.h"
#include "common/rng.h"
#include "envs/core/episode_tally.h"
#include "envs/core/vector_env.h"

namespace airpilot::agents {

using core::BatchMatrix;
using core::ClipToActionBounds;
using core::VectorEnv;

// Episodes the mean return is taken over (SB3's stats_window_size).
inline constexpr int kEpisodeWindow = 100;

// What the Learn callback sees after each rollout and update. Losses are means over the
// update's minibatches (approx_kl over the last epoch's, loss of the last minibatch), as SB3
// logs them.
struct PpoStats {
  int64_t timesteps = 0;             // env steps so far, all envs together
  int64_t iterations = 0;            // rollouts (and updates) so far
  int64_t episodes = 0;              // episodes finished so far
  double mean_episode_return = 0.0;  // over the last kEpisodeWindow episodes; NaN before one ends
  double mean_episode_length = 0.0;  // likewise
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double entropy_loss = 0.0;  // -entropy
  double entropy = 0.0;       // of the policy after the update, per sample
  double loss = 0.0;
  double approx_kl = 0.0;
  double clip_fraction = 0.0;
  double explained_variance = 0.0;  // of the rollout's values for its returns
  double std = 0.0;                 // mean exp(log_std) after the update
  double grad_norm = 0.0;           // mean gradient norm before clipping

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.timesteps, s.iterations, s.episodes, s.mean_episode_return, s.mean_episode_length,
          s.policy_loss, s.value_loss, s.entropy_loss, s.entropy, s.loss, s.approx_kl,
          s.clip_fraction, s.explained_variance, s.std, s.grad_norm);
  }
};

// Return false to stop Learn after this update.
using PpoCallback = std::function<bool(const PpoStats&)>;

// Everything a checkpoint holds: with it (and the env's own state) training continues exactly.
struct PpoState {
  Eigen::VectorXf parameters;
  nn::AdamState adam;
  RunningMeanStd observation_rms;
  Rng rollout_rng;  // action noise while collecting
  Rng shuffle_rng;  // minibatch permutations
  Rng act_rng;      // stochastic Act(), apart so that evaluating does not shift training
  int64_t timesteps = 0;
  int64_t iterations = 0;
  int64_t episodes = 0;
  // Rollout position: whether the env has been reset by this trainer, and each env's running
  // episode return and length (checkpoints are taken between updates, so the buffer is empty).
  bool env_started = false;
  std::vector<core::EpisodeTally> running_episodes;  // one per env
  // Ring of the last kEpisodeWindow finished episodes.
  Eigen::VectorXd recent_returns;
  Eigen::VectorXd recent_lengths;
  int64_t recent_count = 0;
};

// The first part of the state that holds a NaN or an infinity ("network parameters", "Adam
// moments", "observation statistics"), or "" when all is finite: a checkpoint with one is refused
// on load, and training stops before it would write one.
std::string NonFinitePart(const PpoState& s);

class PpoTrainer {
 public:
  // Throws BadInputError listing every PpoParams::Validate(num_envs) error.
  PpoTrainer(int observation_size, int action_size, int num_envs, const PpoParams& params);

  // A trainer with the architecture and hyperparameters stored in the checkpoint, and its state.
  // Throws std::runtime_error on a stream that is not a checkpoint, truncated or corrupt.
  static PpoTrainer FromCheckpoint(std::istream& in);

  // Trains until timesteps() >= total_timesteps (a total counted from the trainer's start, so a
  // trainer resumed from a checkpoint and given the same total ends where an uninterrupted run
  // ends), or until the callback returns false; returns after an update either way. The first
  // call resets the env; later calls, and calls on a loaded trainer whose run had started,
  // continue the env from where it stands: the caller hands in the same env, or one restored to
  // the state it had when the checkpoint was saved (VectorEnv::WriteState/ReadState).
  // Throws std::logic_error (the caller's bug) if the env's sizes do not match the trainer's.
  void Learn(VectorEnv& env, int64_t total_timesteps, const PpoCallback& callback = {});

  // The two halves of one Learn iteration, for benchmarks and tests: n_steps steps of every env
  // into the rollout buffer (with GAE), then n_epochs over it. Update returns its statistics.
  void CollectRollout(VectorEnv& env);
  PpoStats Update();

  // Actions for raw (unnormalised) observations, one row per env: the Gaussian means when
  // deterministic, else samples (from an Rng of their own). Unclipped: clip them to the env's
  // bounds (ClipToActionBounds) as SB3's predict does.
  BatchMatrix Act(const BatchMatrix& observations, bool deterministic);
  void Act(const BatchMatrix& observations, bool deterministic, BatchMatrix& actions);
  // V(observation) for raw observations.
  Eigen::VectorXf PredictValues(const BatchMatrix& observations);

  // For tests that hold this PPO's update against another implementation's (tests/python): a
  // parameter vector of the layout's size (Adam starts afresh), the rollout buffer to fill in
  // place of CollectRollout (observations as the policy sees them, advantages and returns
  // included), and the last minibatch's gradient after Update (after the norm clip).
  void SetParameters(const Eigen::VectorXf& parameters);
  RolloutBuffer& mutable_rollout() { return rollout_; }
  const Eigen::VectorXf& last_gradient() const { return gradient_; }

  // Makes the next rollout start by resetting the env (as the first one does), e.g. to go on
  // training a loaded policy on a fresh env whose state was not saved with it.
  void ResetEnvOnNextRollout() { state_.env_started = false; }

  // The full training state in a versioned binary format whose header names the architecture
  // and stores the hyperparameters (agents/ppo/ppo_checkpoint.h). Save between updates (from the
  // callback or after Learn).
  void Save(std::ostream& out) const;
  // Replaces the state with a checkpoint's. Throws std::runtime_error (and keeps the current
  // state) if the stream is not a checkpoint, is truncated, holds a non-finite value (see
  // NonFinitePart) or holds another architecture
  // (sizes, trunk, normalisation, n_envs). This trainer's other hyperparameters are kept, so a
  // run can go on with, e.g., another learning rate.
  void Load(std::istream& in);

  const PpoParams& params() const { return params_; }
  int num_envs() const { return num_envs_; }
  const ActorCriticLayout& layout() const { return layout_; }
  const PpoState& state() const { return state_; }
  const Eigen::VectorXf& parameters() const { return state_.parameters; }
  const RolloutBuffer& rollout() const { return rollout_; }
  int64_t timesteps() const { return state_.timesteps; }
  int64_t iterations() const { return state_.iterations; }
  double mean_episode_return() const;  // NaN before an episode has finished

 private:
  void CheckEnv(const VectorEnv& env) const;
  void StartEnv(VectorEnv& env);
  // Raw observations -> what the policy sees (normalised or copied), rows of `out`.
  void PolicyInput(const BatchMatrix& raw, Eigen::Ref<BatchMatrix> out) const;
  void RecordEpisode(double episode_return, int64_t length);
  void EnsureActCapacity(int n);

  // CollectRollout's stages, one rollout step at rows row0 ... row0 + n_envs - 1 of the buffer.
  // The Gaussian's inverse variances (into inverse_variance_) and its log normaliser, for the
  // rollout's log-probabilities.
  float PrepareActionNoise();
  // The policy on the env's observations: sampled actions, values and log-probabilities into
  // the buffer, the sampled actions clipped to the env's bounds into clipped_actions_.
  void SampleActions(const VectorEnv& env, int row0, float log_norm);
  // After env.Step: the observation statistics, rewards, dones and finished episodes; the rows
  // truncated (not terminated) into bootstrap_rows_.
  void RecordStep(const VectorEnv& env, int row0);
  // reward += gamma * V(final observation) on the rows truncated this step.
  void BootstrapTruncations(const VectorEnv& env, int row0);
  // The values of the observations after the last step, then GAE over the buffer.
  void FinishRollout(const VectorEnv& env);

  // Update's stages: a new permutation of the buffer's samples per epoch, samples start ...
  // start + m - 1 of it into the minibatch buffers, one loss-gradient-clip-Adam step on them
  // (its losses added to the update's sums), and the update's PpoStats from those sums.
  struct UpdateSums;
  void ShuffleSamples();
  void GatherMinibatch(int start, int m);
  void TrainMinibatch(int m, const PpoLossCoefficients& coefficients, const nn::AdamParams& adam,
                      UpdateSums& sums);
  PpoStats StatsOf(const UpdateSums& sums) const;

  PpoParams params_;
  int num_envs_;
  ActorCriticLayout layout_;
  PpoState state_;
  RolloutBuffer rollout_;
  // Preallocated so that neither collecting nor updating allocates per step or minibatch.
  ActorCriticWorkspace<float> rollout_ws_;  // n_envs rows
  PpoLossWorkspace<float> loss_ws_;         // batch_size rows
  ActorCriticWorkspace<float> act_ws_;      // grows with Act's batches
  BatchMatrix act_input_;
  BatchMatrix step_input_, step_actions_, clipped_actions_, final_input_;
  Eigen::VectorXf last_values_, inverse_variance_, gradient_;
  std::vector<int> bootstrap_rows_;
  std::vector<int> permutation_;
  BatchMatrix minibatch_observations_, minibatch_actions_;
  Eigen::VectorXf minibatch_log_probs_, minibatch_advantages_, minibatch_returns_;
};

}  // namespace airpilot::agents
