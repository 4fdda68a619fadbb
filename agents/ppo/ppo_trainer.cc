#include "agents/ppo/ppo_trainer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "agents/nn/gradient_clipping.h"
#include "agents/ppo/ppo_checkpoint.h"
#include "common/binary_io.h"
#include "common/errors.h"

namespace airpilot::agents {
namespace {

PpoParams CheckedParams(const PpoParams& params, int num_envs) {
  const std::vector<ParamError> errors = params.Validate(num_envs);
  if (!errors.empty()) {
    std::string message = "invalid PPO parameters:";
    for (const ParamError& e : errors) message += " " + e.key + ": " + e.message + ";";
    throw BadInputError(message);
  }
  return params;
}

ActorCriticShape ShapeOf(int observation_size, int action_size, const PpoParams& params) {
  ActorCriticShape shape;
  shape.observation_size = observation_size;
  shape.action_size = action_size;
  shape.hidden_size = params.hidden_size;
  shape.hidden_layers = params.hidden_layers;
  shape.shared_trunk = params.shared_trunk;
  return shape;
}

PpoLossCoefficients LossCoefficientsOf(const PpoParams& params) {
  PpoLossCoefficients coefficients;
  coefficients.clip_range = params.clip_range;
  coefficients.ent_coef = params.ent_coef;
  coefficients.vf_coef = params.vf_coef;
  coefficients.normalize_advantage = params.normalize_advantage;
  return coefficients;
}

nn::AdamParams AdamParamsOf(const PpoParams& params) {
  nn::AdamParams adam;
  adam.learning_rate = params.learning_rate;
  adam.eps = params.adam_eps;
  return adam;
}

}  // namespace

std::string NonFinitePart(const PpoState& s) {
  if (!s.parameters.allFinite()) return "network parameters";
  if (!s.adam.m.allFinite() || !s.adam.v.allFinite()) return "Adam moments";
  if (!s.observation_rms.mean.allFinite() || !s.observation_rms.var.allFinite() ||
      !std::isfinite(s.observation_rms.count)) {
    return "observation statistics";
  }
  return "";
}

PpoTrainer::PpoTrainer(int observation_size, int action_size, int num_envs, const PpoParams& params)
    : params_(CheckedParams(params, num_envs)),
      num_envs_(num_envs),
      layout_(MakeActorCriticLayout(ShapeOf(observation_size, action_size, params))) {
  // Streams of one seed: 0 initialises the weights (used once), 1-3 as named in PpoState.
  const auto seed = static_cast<uint64_t>(params_.seed);
  Rng init_rng(seed, 0);
  state_.parameters = Eigen::VectorXf::Zero(layout_.parameter_count);
  InitActorCritic(layout_, params_.log_std_init, params_.initial_action, init_rng,
                  state_.parameters.data());
  state_.adam = nn::MakeAdamState(layout_.parameter_count);
  state_.observation_rms = MakeRunningMeanStd(observation_size);
  state_.rollout_rng.Seed(seed, 1);
  state_.shuffle_rng.Seed(seed, 2);
  state_.act_rng.Seed(seed, 3);
  state_.running_episodes.assign(num_envs, {});
  state_.recent_returns = Eigen::VectorXd::Zero(kEpisodeWindow);
  state_.recent_lengths = Eigen::VectorXd::Zero(kEpisodeWindow);

  rollout_ = MakeRolloutBuffer(params_.n_steps, num_envs, observation_size, action_size);
  rollout_ws_ = MakeActorCriticWorkspace<float>(layout_, num_envs);
  loss_ws_ = MakePpoLossWorkspace<float>(layout_, params_.batch_size);
  step_input_ = BatchMatrix::Zero(num_envs, observation_size);
  step_actions_ = BatchMatrix::Zero(num_envs, action_size);
  clipped_actions_ = BatchMatrix::Zero(num_envs, action_size);
  final_input_ = BatchMatrix::Zero(num_envs, observation_size);
  last_values_ = Eigen::VectorXf::Zero(num_envs);
  inverse_variance_ = Eigen::VectorXf::Zero(action_size);
  gradient_ = Eigen::VectorXf::Zero(layout_.parameter_count);
  bootstrap_rows_.reserve(num_envs);
  permutation_.resize(rollout_.size());
  minibatch_observations_ = BatchMatrix::Zero(params_.batch_size, observation_size);
  minibatch_actions_ = BatchMatrix::Zero(params_.batch_size, action_size);
  minibatch_log_probs_ = Eigen::VectorXf::Zero(params_.batch_size);
  minibatch_advantages_ = Eigen::VectorXf::Zero(params_.batch_size);
  minibatch_returns_ = Eigen::VectorXf::Zero(params_.batch_size);
}

PpoTrainer PpoTrainer::FromCheckpoint(std::istream& in) {
  using ppo_checkpoint::Architecture;
  BinaryReader r(in);
  const ppo_checkpoint::Header h = ppo_checkpoint::ReadHeader(r);
  const Architecture& a = h.architecture;
  PpoParams params = h.params;
  PpoTrainer trainer = [&] {
    try {
      return PpoTrainer(a.observation_size, a.action_size, a.num_envs, params);
    } catch (const BadInputError& e) {
      throw std::runtime_error(std::string("checkpoint holds unusable parameters: ") + e.what());
    }
  }();
  if (ppo_checkpoint::ArchitectureOf(trainer.layout_, trainer.num_envs_, trainer.params_) != a) {
    throw std::runtime_error("checkpoint corrupt: its architecture (" + a.ToString() +
                             ") disagrees with its hyperparameters");
  }
  ppo_checkpoint::ReadState(r, trainer.state_);
  return trainer;
}

void PpoTrainer::Save(std::ostream& out) const {
  BinaryWriter w(out);
  ppo_checkpoint::WriteHeader(w, ppo_checkpoint::ArchitectureOf(layout_, num_envs_, params_),
                              params_);
  ppo_checkpoint::WriteState(w, state_);
}

void PpoTrainer::Load(std::istream& in) {
  BinaryReader r(in);
  const ppo_checkpoint::Header h = ppo_checkpoint::ReadHeader(r);
  const ppo_checkpoint::Architecture mine =
      ppo_checkpoint::ArchitectureOf(layout_, num_envs_, params_);
  if (h.architecture != mine) {
    throw std::runtime_error("checkpoint architecture (" + h.architecture.ToString() +
                             ") does not match this trainer (" + mine.ToString() + ")");
  }
  // Into a copy, so that a stream that fails half-way leaves this trainer as it was.
  PpoState loaded = state_;
  ppo_checkpoint::ReadState(r, loaded);
  state_ = std::move(loaded);
}

double PpoTrainer::mean_episode_return() const {
  const int64_t n = std::min<int64_t>(state_.recent_count, kEpisodeWindow);
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return state_.recent_returns.head(n).mean();
}

void PpoTrainer::RecordEpisode(double episode_return, int64_t length) {
  const int64_t slot = state_.recent_count % kEpisodeWindow;
  state_.recent_returns(slot) = episode_return;
  state_.recent_lengths(slot) = static_cast<double>(length);
  ++state_.recent_count;
  ++state_.episodes;
}

void PpoTrainer::CheckEnv(const VectorEnv& env) const {
  if (env.num_envs() != num_envs_ || env.observation_size() != layout_.shape.observation_size ||
      env.action_size() != layout_.shape.action_size) {
    std::ostringstream s;
    s << "PpoTrainer: env has " << env.num_envs() << " envs, obs " << env.observation_size()
      << ", act " << env.action_size() << "; the trainer was built for " << num_envs_
      << " envs, obs " << layout_.shape.observation_size << ", act " << layout_.shape.action_size;
    throw std::logic_error(s.str());
  }
}

void PpoTrainer::StartEnv(VectorEnv& env) {
  env.Reset();
  if (params_.normalize_observations) {
    UpdateRunningMeanStd(env.observations(), state_.observation_rms);
  }
  std::fill(state_.running_episodes.begin(), state_.running_episodes.end(), core::EpisodeTally{});
  state_.env_started = true;
}

void PpoTrainer::PolicyInput(const BatchMatrix& raw, Eigen::Ref<BatchMatrix> out) const {
  if (params_.normalize_observations) {
    NormalizeObservations(state_.observation_rms, raw, out);
  } else {
    out = raw;
  }
}

void PpoTrainer::Learn(VectorEnv& env, int64_t total_timesteps, const PpoCallback& callback) {
  CheckEnv(env);
  while (state_.timesteps < total_timesteps) {
    CollectRollout(env);
    const PpoStats stats = Update();
    if (callback && !callback(stats)) break;
  }
}

void PpoTrainer::CollectRollout(VectorEnv& env) {
  CheckEnv(env);
  if (!state_.env_started) StartEnv(env);
  const float log_norm = PrepareActionNoise();
  for (int t = 0; t < params_.n_steps; ++t) {
    const int row0 = t * num_envs_;
    SampleActions(env, row0, log_norm);
    env.Step(clipped_actions_);
    state_.timesteps += num_envs_;
    RecordStep(env, row0);
    BootstrapTruncations(env, row0);
  }
  FinishRollout(env);
}

float PpoTrainer::PrepareActionNoise() {
  const int a = layout_.shape.action_size;
  const float* log_std = state_.parameters.data() + layout_.log_std_offset;
  for (int j = 0; j < a; ++j) inverse_variance_(j) = GaussianInverseVariance(log_std[j]);
  return GaussianLogNormalizer(log_std, a);
}

void PpoTrainer::SampleActions(const VectorEnv& env, int row0, float log_norm) {
  const int n = num_envs_;
  const int a = layout_.shape.action_size;
  const float* p = state_.parameters.data();
  const float* log_std = p + layout_.log_std_offset;
  auto observations = rollout_.observations.middleRows(row0, n);
  PolicyInput(env.observations(), observations);
  ActorCriticForward<float>(layout_, p, observations, rollout_ws_);
  const auto means = ActionMeans(layout_, rollout_ws_, n);
  const auto values = Values(layout_, rollout_ws_, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < a; ++j) {
      const float noise = static_cast<float>(state_.rollout_rng.Normal());
      step_actions_(i, j) = means(i, j) + std::exp(log_std[j]) * noise;
    }
    rollout_.values(row0 + i) = values(i);
    rollout_.log_probs(row0 + i) = DiagGaussianLogProb(
        step_actions_.row(i).data(), means.row(i).data(), inverse_variance_.data(), log_norm, a);
  }
  rollout_.actions.middleRows(row0, n) = step_actions_;
  clipped_actions_ = step_actions_;
  ClipToActionBounds(env.spec(), clipped_actions_);
}

void PpoTrainer::RecordStep(const VectorEnv& env, int row0) {
  // As VecNormalize: the statistics take in the new observations (reset ones where an
  // episode ended) before they normalise anything, final observations included.
  if (params_.normalize_observations) {
    UpdateRunningMeanStd(env.observations(), state_.observation_rms);
  }
  const Eigen::VectorXf& rewards = env.rewards();
  const std::vector<uint8_t>& terminated = env.terminated();
  const std::vector<uint8_t>& truncated = env.truncated();
  bootstrap_rows_.clear();
  for (int i = 0; i < num_envs_; ++i) {
    state_.running_episodes[i].Add(rewards(i));
    const bool done = terminated[i] || truncated[i];
    rollout_.dones[row0 + i] = done;
    rollout_.rewards(row0 + i) = rewards(i);
    if (done) {
      const core::EpisodeTally episode = state_.running_episodes[i].TakeAndClear();
      RecordEpisode(episode.episode_return, episode.length);
    }
    if (truncated[i] && !terminated[i]) bootstrap_rows_.push_back(i);
  }
}

void PpoTrainer::BootstrapTruncations(const VectorEnv& env, int row0) {
  if (bootstrap_rows_.empty()) return;
  const float gamma = static_cast<float>(params_.gamma);
  const Eigen::VectorXf& rewards = env.rewards();
  const int k = static_cast<int>(bootstrap_rows_.size());
  for (int r = 0; r < k; ++r) {
    final_input_.row(r) = env.final_observations().row(bootstrap_rows_[r]);
  }
  auto finals = final_input_.topRows(k);
  if (params_.normalize_observations) {
    NormalizeObservations(state_.observation_rms, finals, finals);
  }
  ActorCriticForward<float>(layout_, state_.parameters.data(), finals, rollout_ws_);
  const auto final_values = Values(layout_, rollout_ws_, k);
  for (int r = 0; r < k; ++r) {
    const int i = bootstrap_rows_[r];
    rollout_.rewards(row0 + i) =
        BootstrappedReward(rewards(i), false, true, final_values(r), gamma);
  }
}

void PpoTrainer::FinishRollout(const VectorEnv& env) {
  PolicyInput(env.observations(), step_input_);
  ActorCriticForward<float>(layout_, state_.parameters.data(), step_input_, rollout_ws_);
  last_values_ = Values(layout_, rollout_ws_, num_envs_);
  ComputeGae(last_values_, static_cast<float>(params_.gamma),
             static_cast<float>(params_.gae_lambda), rollout_);
}

void PpoTrainer::SetParameters(const Eigen::VectorXf& parameters) {
  if (parameters.size() != layout_.parameter_count) {
    throw BadInputError("PpoTrainer::SetParameters: " + std::to_string(parameters.size()) +
                        " parameters for a layout of " + std::to_string(layout_.parameter_count));
  }
  state_.parameters = parameters;
  state_.adam = nn::MakeAdamState(layout_.parameter_count);
}

// Sums over one update's minibatches, for its statistics.
struct PpoTrainer::UpdateSums {
  double policy_loss = 0.0, value_loss = 0.0, entropy_loss = 0.0, clip_fraction = 0.0;
  double grad_norm = 0.0;
  double last_epoch_kl = 0.0, last_loss = 0.0;
  int64_t minibatches = 0, last_epoch_minibatches = 0;
};

PpoStats PpoTrainer::Update() {
  const int total = rollout_.size();
  const int batch = params_.batch_size;
  const PpoLossCoefficients coefficients = LossCoefficientsOf(params_);
  const nn::AdamParams adam = AdamParamsOf(params_);
  UpdateSums sums;
  for (int epoch = 0; epoch < params_.n_epochs; ++epoch) {
    ShuffleSamples();
    sums.last_epoch_kl = 0.0;
    sums.last_epoch_minibatches = 0;
    for (int start = 0; start < total; start += batch) {
      const int m = std::min(batch, total - start);
      GatherMinibatch(start, m);
      TrainMinibatch(m, coefficients, adam, sums);
    }
  }
  ++state_.iterations;
  return StatsOf(sums);
}

void PpoTrainer::ShuffleSamples() {
  // A fresh permutation of all samples each epoch (np.random.permutation in SB3), by
  // Fisher-Yates on this trainer's own Rng.
  const int total = rollout_.size();
  for (int i = 0; i < total; ++i) permutation_[i] = i;
  for (int i = total - 1; i > 0; --i) {
    const int j = static_cast<int>(state_.shuffle_rng.Uniform() * (i + 1));
    std::swap(permutation_[i], permutation_[j]);
  }
}

void PpoTrainer::GatherMinibatch(int start, int m) {
  for (int k = 0; k < m; ++k) {
    const int src = permutation_[start + k];
    minibatch_observations_.row(k) = rollout_.observations.row(src);
    minibatch_actions_.row(k) = rollout_.actions.row(src);
    minibatch_log_probs_(k) = rollout_.log_probs(src);
    minibatch_advantages_(k) = rollout_.advantages(src);
    minibatch_returns_(k) = rollout_.returns(src);
  }
}

void PpoTrainer::TrainMinibatch(int m, const PpoLossCoefficients& coefficients,
                                const nn::AdamParams& adam, UpdateSums& sums) {
  const PpoLossStats s = PpoLossAndGradient<float>(
      layout_, state_.parameters.data(), minibatch_observations_.topRows(m),
      minibatch_actions_.topRows(m), minibatch_log_probs_.head(m), minibatch_advantages_.head(m),
      minibatch_returns_.head(m), coefficients, loss_ws_, gradient_.data());
  sums.grad_norm += nn::ClipGradientNorm(gradient_, params_.max_grad_norm);
  nn::AdamStep(adam, gradient_, state_.adam, state_.parameters);
  sums.policy_loss += s.policy_loss;
  sums.value_loss += s.value_loss;
  sums.entropy_loss += s.entropy_loss;
  sums.clip_fraction += s.clip_fraction;
  sums.last_epoch_kl += s.approx_kl;
  sums.last_loss = s.loss;
  ++sums.minibatches;
  ++sums.last_epoch_minibatches;
}

PpoStats PpoTrainer::StatsOf(const UpdateSums& sums) const {
  PpoStats stats;
  stats.timesteps = state_.timesteps;
  stats.iterations = state_.iterations;
  stats.episodes = state_.episodes;
  stats.mean_episode_return = mean_episode_return();
  const int64_t window = std::min<int64_t>(state_.recent_count, kEpisodeWindow);
  stats.mean_episode_length = window == 0 ? std::numeric_limits<double>::quiet_NaN()
                                          : state_.recent_lengths.head(window).mean();
  stats.policy_loss = sums.policy_loss / sums.minibatches;
  stats.value_loss = sums.value_loss / sums.minibatches;
  stats.entropy_loss = sums.entropy_loss / sums.minibatches;
  stats.clip_fraction = sums.clip_fraction / sums.minibatches;
  stats.grad_norm = sums.grad_norm / sums.minibatches;
  stats.approx_kl = sums.last_epoch_kl / sums.last_epoch_minibatches;
  stats.loss = sums.last_loss;
  stats.explained_variance = ExplainedVariance(rollout_);
  const auto log_std = state_.parameters.segment(layout_.log_std_offset, layout_.shape.action_size);
  stats.std = 0.0;
  stats.entropy = 0.0;
  for (int j = 0; j < layout_.shape.action_size; ++j) {
    stats.std += std::exp(static_cast<double>(log_std(j))) / layout_.shape.action_size;
    stats.entropy += 0.5 + kLogSqrt2Pi + log_std(j);
  }
  return stats;
}

void PpoTrainer::EnsureActCapacity(int n) {
  if (act_ws_.policy.capacity >= n) return;
  act_ws_ = MakeActorCriticWorkspace<float>(layout_, n);
  act_input_ = BatchMatrix::Zero(n, layout_.shape.observation_size);
}

void PpoTrainer::Act(const BatchMatrix& observations, bool deterministic, BatchMatrix& actions) {
  const int n = static_cast<int>(observations.rows());
  const int a = layout_.shape.action_size;
  if (observations.cols() != layout_.shape.observation_size) {
    throw std::logic_error("PpoTrainer::Act: observations must have observation_size columns");
  }
  EnsureActCapacity(n);
  auto input = act_input_.topRows(n);
  PolicyInput(observations, input);
  ActorCriticForward<float>(layout_, state_.parameters.data(), input, act_ws_);
  actions.resize(n, a);
  actions = ActionMeans(layout_, act_ws_, n);
  if (deterministic) return;
  const float* log_std = state_.parameters.data() + layout_.log_std_offset;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < a; ++j) {
      actions(i, j) += std::exp(log_std[j]) * static_cast<float>(state_.act_rng.Normal());
    }
  }
}

BatchMatrix PpoTrainer::Act(const BatchMatrix& observations, bool deterministic) {
  BatchMatrix actions;
  Act(observations, deterministic, actions);
  return actions;
}

Eigen::VectorXf PpoTrainer::PredictValues(const BatchMatrix& observations) {
  const int n = static_cast<int>(observations.rows());
  if (observations.cols() != layout_.shape.observation_size) {
    throw std::logic_error(
        "PpoTrainer::PredictValues: observations must have observation_size columns");
  }
  EnsureActCapacity(n);
  auto input = act_input_.topRows(n);
  PolicyInput(observations, input);
  ActorCriticForward<float>(layout_, state_.parameters.data(), input, act_ws_);
  return Values(layout_, act_ws_, n);
}

}  // namespace airpilot::agents
