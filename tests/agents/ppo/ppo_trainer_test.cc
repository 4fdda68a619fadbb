#include "agents/ppo/ppo_trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/errors.h"
#include "envs/pendulum/pendulum_env.h"
#include "tests/support/allocation_counter.h"

namespace airpilot::agents {
namespace {

using pendulum::PendulumVecEnv;

// Small enough for a fast test, large enough that rollouts cross pendulum truncations (200
// steps) at different points of the buffer.
PpoParams SmallParams(bool shared = true, bool normalize = false) {
  PpoParams p;
  p.n_steps = 96;
  p.batch_size = 40;  // 192 samples: the last minibatch of each epoch is short (32)
  p.n_epochs = 2;
  p.hidden_size = 16;
  p.learning_rate = 1e-3;
  p.shared_trunk = shared;
  p.normalize_observations = normalize;
  p.ent_coef = 0.01;
  p.seed = 3;
  return p;
}

std::string Checkpoint(const PpoTrainer& t) {
  std::ostringstream out;
  t.Save(out);
  return out.str();
}

PpoTrainer FromBytes(const std::string& bytes) {
  std::istringstream in(bytes);
  return PpoTrainer::FromCheckpoint(in);
}

TEST(PpoTrainerTest, InvalidParamsThrowInvalidArgument) {
  PpoParams p;
  p.learning_rate = -1.0;
  EXPECT_THROW(PpoTrainer(3, 1, 1, p), airpilot::BadInputError);
  p = PpoParams();
  p.n_steps = 8;
  EXPECT_THROW(PpoTrainer(3, 1, 4, p), airpilot::BadInputError);  // batch 64 > 32
}

TEST(PpoTrainerTest, EnvOfAnotherShapeIsRejected) {
  PpoTrainer trainer(3, 1, 2, SmallParams());
  PendulumVecEnv env(3, 0);
  EXPECT_THROW(trainer.Learn(env, 1000), std::logic_error);
}

TEST(PpoTrainerTest, LearnCountsStepsAndReportsStats) {
  PendulumVecEnv env(2, 0);
  PpoTrainer trainer(3, 1, 2, SmallParams());
  std::vector<PpoStats> seen;
  trainer.Learn(env, 1000, [&](const PpoStats& s) {
    seen.push_back(s);
    return true;
  });
  // 192 steps per rollout; Learn stops at the first total >= 1000.
  ASSERT_EQ(seen.size(), 6u);
  EXPECT_EQ(trainer.timesteps(), 6 * 192);
  EXPECT_EQ(seen.back().timesteps, 6 * 192);
  EXPECT_EQ(seen.back().iterations, 6);
  EXPECT_TRUE(std::isnan(seen[0].mean_episode_return));  // no episode has ended after 96 steps
  EXPECT_EQ(seen.back().episodes, 2 * (6 * 96 / 200));
  EXPECT_DOUBLE_EQ(seen.back().mean_episode_length, 200.0);
  EXPECT_LT(seen.back().mean_episode_return, 0.0);
  const float* log_std = trainer.parameters().data() + trainer.layout().log_std_offset;
  EXPECT_NEAR(seen.back().entropy, DiagGaussianEntropy(log_std, 1), 1e-6);
  EXPECT_NEAR(seen.back().std, std::exp(log_std[0]), 1e-6);
  for (const PpoStats& s : seen) {
    EXPECT_TRUE(std::isfinite(s.loss));
    EXPECT_TRUE(std::isfinite(s.value_loss));
    EXPECT_GE(s.approx_kl, 0.0);
    EXPECT_GE(s.clip_fraction, 0.0);
    EXPECT_LE(s.clip_fraction, 1.0);
    EXPECT_GT(s.std, 0.0);
    EXPECT_NEAR(s.entropy, -s.entropy_loss, 0.05);  // after vs during the update
    EXPECT_GT(s.grad_norm, 0.0);
  }
}

TEST(PpoTrainerTest, CallbackCanStop) {
  PendulumVecEnv env(2, 0);
  PpoTrainer trainer(3, 1, 2, SmallParams());
  int calls = 0;
  trainer.Learn(env, 100000, [&](const PpoStats&) { return ++calls < 2; });
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(trainer.iterations(), 2);
}

TEST(PpoTrainerTest, SameSeedSamePolicyBitForBit) {
  for (bool shared : {true, false}) {
    PendulumVecEnv env_a(2, 7), env_b(2, 7);
    PpoTrainer a(3, 1, 2, SmallParams(shared, true)), b(3, 1, 2, SmallParams(shared, true));
    a.Learn(env_a, 600);
    b.Learn(env_b, 600);
    EXPECT_EQ(a.parameters(), b.parameters());
    EXPECT_EQ(a.state().adam.v, b.state().adam.v);
    EXPECT_EQ(Checkpoint(a).size(), Checkpoint(b).size());
  }
  PpoParams other = SmallParams();
  other.seed = 4;
  PendulumVecEnv env_a(2, 7), env_b(2, 7);
  PpoTrainer a(3, 1, 2, SmallParams()), b(3, 1, 2, other);
  a.Learn(env_a, 200);
  b.Learn(env_b, 200);
  EXPECT_NE(a.parameters(), b.parameters());
}

TEST(PpoTrainerTest, CheckpointRoundTripGivesTheSameActions) {
  PendulumVecEnv env(2, 1);
  PpoTrainer trainer(3, 1, 2, SmallParams(false, true));
  trainer.Learn(env, 400);
  PpoTrainer loaded = FromBytes(Checkpoint(trainer));
  EXPECT_EQ(loaded.parameters(), trainer.parameters());
  EXPECT_EQ(loaded.timesteps(), trainer.timesteps());
  EXPECT_EQ(loaded.params().shared_trunk, false);
  EXPECT_EQ(loaded.params().hidden_size, 16);
  EXPECT_DOUBLE_EQ(loaded.params().learning_rate, 1e-3);
  EXPECT_EQ(loaded.state().observation_rms.mean, trainer.state().observation_rms.mean);
  const BatchMatrix obs = env.observations();
  EXPECT_EQ(loaded.Act(obs, true), trainer.Act(obs, true));
  EXPECT_EQ(loaded.Act(obs, false), trainer.Act(obs, false));  // the act Rng travels too
  EXPECT_EQ(loaded.PredictValues(obs), trainer.PredictValues(obs));
}

// Resuming from a checkpoint (trainer + env) between updates ends exactly where an
// uninterrupted run of the same seed ends.
class PpoResumeTest : public ::testing::TestWithParam<std::tuple<bool, bool>> {};

TEST_P(PpoResumeTest, ResumedRunEndsBitwiseWhereTheUninterruptedOneEnds) {
  const auto [shared, normalize] = GetParam();
  const PpoParams params = SmallParams(shared, normalize);
  const int64_t total = 5 * 192;

  PendulumVecEnv env_full(2, 11);
  PpoTrainer full(3, 1, 2, params);
  PpoStats full_last;
  full.Learn(env_full, total, [&](const PpoStats& s) {
    full_last = s;
    return true;
  });

  // Stop after two updates, checkpoint both, throw them away, and go on from the bytes.
  std::string trainer_bytes, env_bytes;
  {
    PendulumVecEnv env(2, 11);
    PpoTrainer first(3, 1, 2, params);
    first.Learn(env, total, [&](const PpoStats& s) { return s.iterations < 2; });
    ASSERT_EQ(first.iterations(), 2);
    trainer_bytes = Checkpoint(first);
    std::ostringstream e;
    env.WriteState(e);
    env_bytes = e.str();
  }
  PendulumVecEnv env(2, 999);  // another seed: Load must restore everything
  std::istringstream e(env_bytes);
  env.ReadState(e);
  PpoTrainer resumed(3, 1, 2, params);
  std::istringstream t(trainer_bytes);
  resumed.Load(t);
  PpoStats resumed_last;
  resumed.Learn(env, total, [&](const PpoStats& s) {
    resumed_last = s;
    return true;
  });

  EXPECT_EQ(resumed.iterations(), full.iterations());
  EXPECT_EQ(resumed.timesteps(), full.timesteps());
  EXPECT_EQ(resumed.parameters(), full.parameters());
  EXPECT_EQ(resumed.state().adam.m, full.state().adam.m);
  EXPECT_EQ(resumed.state().adam.v, full.state().adam.v);
  EXPECT_EQ(resumed.state().adam.step, full.state().adam.step);
  EXPECT_EQ(resumed.state().observation_rms.var, full.state().observation_rms.var);
  EXPECT_EQ(resumed.state().rollout_rng, full.state().rollout_rng);
  EXPECT_EQ(resumed.state().shuffle_rng, full.state().shuffle_rng);
  EXPECT_EQ(resumed_last.loss, full_last.loss);
  EXPECT_EQ(resumed_last.mean_episode_return, full_last.mean_episode_return);
  EXPECT_EQ(env.observations(), env_full.observations());
}

INSTANTIATE_TEST_SUITE_P(Variants, PpoResumeTest,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool()));

TEST(PpoCheckpointTest, TruncatedStreamThrowsAndLeavesTheTrainerAlone) {
  PendulumVecEnv env(2, 1);
  PpoTrainer trainer(3, 1, 2, SmallParams());
  trainer.Learn(env, 200);
  const std::string bytes = Checkpoint(trainer);
  PpoTrainer target(3, 1, 2, SmallParams());
  const Eigen::VectorXf before = target.parameters();
  for (size_t cut :
       {size_t{0}, size_t{5}, size_t{20}, bytes.size() / 3, bytes.size() / 2, bytes.size() - 1}) {
    const std::string part = bytes.substr(0, cut);
    EXPECT_THROW(FromBytes(part), std::runtime_error) << "cut at " << cut;
    std::istringstream in(part);
    EXPECT_THROW(target.Load(in), std::runtime_error) << "cut at " << cut;
    EXPECT_EQ(target.parameters(), before);
  }
}

TEST(PpoCheckpointTest, WrongArchitectureThrowsANamedError) {
  PpoTrainer trainer(3, 1, 2, SmallParams());
  const std::string bytes = Checkpoint(trainer);
  PpoParams wider = SmallParams();
  wider.hidden_size = 32;
  PpoParams separate = SmallParams(false);
  PpoParams normalised = SmallParams(true, true);
  struct Case {
    int obs, act, envs;
    PpoParams params;
  };
  for (const Case& c :
       {Case{3, 1, 2, wider}, Case{3, 1, 2, separate}, Case{3, 1, 2, normalised},
        Case{4, 1, 2, SmallParams()}, Case{3, 2, 2, SmallParams()}, Case{3, 1, 4, SmallParams()}}) {
    PpoTrainer other(c.obs, c.act, c.envs, c.params);
    std::istringstream in(bytes);
    try {
      other.Load(in);
      ADD_FAILURE() << "loaded a checkpoint of another architecture";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("architecture"), std::string::npos) << e.what();
    }
  }
}

TEST(PpoCheckpointTest, GarbageIsNotACheckpoint) {
  EXPECT_THROW(FromBytes(std::string(200, 'x')), std::runtime_error);
  std::string bytes = Checkpoint(PpoTrainer(3, 1, 2, SmallParams()));
  bytes[8] = 99;  // the version
  EXPECT_THROW(FromBytes(bytes), std::runtime_error);
}

// A scripted two-env VectorEnv: env 0 is truncated every 3 steps, env 1 terminates every
// 4; final observations differ from every regular one; actions are bounded to [-0.5, 0.5].
class ScriptedEnv : public VectorEnv {
 public:
  ScriptedEnv()
      : spec_(core::EnvSpec::Unbounded(2, 1, 0)),
        obs_(2, 2),
        final_(2, 2),
        rewards_(2),
        terminated_(2, 0),
        truncated_(2, 0) {
    spec_.action_low = {-0.5f};
    spec_.action_high = {0.5f};
  }
  const core::EnvSpec& spec() const override { return spec_; }
  int num_envs() const override { return 2; }
  void Reset() override {
    Fill();
    observed.push_back(obs_);
  }
  void Step(const BatchMatrix& actions) override {
    received.push_back(actions);
    ++t_;
    for (int i = 0; i < 2; ++i) rewards_(i) = 1.0f + i + 0.1f * t_;
    truncated_[0] = t_ % 3 == 0;
    terminated_[1] = t_ % 4 == 0;
    final_.setConstant(-99.0f);
    if (truncated_[0]) final_.row(0) << 5.0f, 0.1f * t_;
    if (terminated_[1]) final_.row(1) << -5.0f, 0.2f * t_;
    finals.push_back(final_);
    Fill();
    observed.push_back(obs_);
  }
  const BatchMatrix& observations() const override { return obs_; }
  const BatchMatrix& final_observations() const override { return final_; }
  const Eigen::VectorXf& rewards() const override { return rewards_; }
  const std::vector<uint8_t>& terminated() const override { return terminated_; }
  const std::vector<uint8_t>& truncated() const override { return truncated_; }
  void WriteState(std::ostream&) const override {
    throw std::logic_error("ScriptedEnv is not checkpointed");
  }
  void ReadState(std::istream&) override {
    throw std::logic_error("ScriptedEnv is not checkpointed");
  }

  // Actions sent, final observations and observations after the reset and after each step.
  std::vector<BatchMatrix> received, finals, observed;

 private:
  void Fill() {
    for (int i = 0; i < 2; ++i) obs_.row(i) << std::sin(0.3f * t_ + i), 0.05f * t_;
  }
  int t_ = 0;
  core::EnvSpec spec_;
  BatchMatrix obs_, final_;
  Eigen::VectorXf rewards_;
  std::vector<uint8_t> terminated_, truncated_;
};

TEST(PpoTrainerTest, BootstrapsTruncationFromTheFinalObservationAndClipsActions) {
  PpoParams p;
  p.n_steps = 12;
  p.batch_size = 8;
  p.gamma = 0.9;
  p.log_std_init = 1.0;  // std e: most samples fall outside [-0.5, 0.5]
  p.hidden_size = 8;
  ScriptedEnv env;
  PpoTrainer trainer(2, 1, 2, p);
  trainer.CollectRollout(env);
  const RolloutBuffer& b = trainer.rollout();
  int outside = 0;
  for (int t = 0; t < 12; ++t) {
    for (int i = 0; i < 2; ++i) {
      const int row = t * 2 + i;
      const float raw = 1.0f + i + 0.1f * (t + 1);
      const bool trunc = i == 0 && (t + 1) % 3 == 0;
      const bool term = i == 1 && (t + 1) % 4 == 0;
      EXPECT_EQ(b.dones[row], trunc || term) << row;
      if (trunc) {
        const BatchMatrix final_obs = env.finals[t].row(0);
        const float v = trainer.PredictValues(final_obs)(0);
        EXPECT_NEAR(b.rewards(row), raw + 0.9f * v, 1e-5) << row;
        EXPECT_GT(std::abs(v), 0.0f);
      } else {
        EXPECT_EQ(b.rewards(row), raw) << row;
      }
      const float sent = env.received[t](i, 0);
      EXPECT_EQ(sent, std::clamp(b.actions(row, 0), -0.5f, 0.5f));
      outside += std::abs(b.actions(row, 0)) > 0.5f;
    }
  }
  EXPECT_GT(outside, 0) << "the buffer must keep the unclipped samples";
}

TEST(PpoTrainerTest, NormalisedBootstrapSeesTheFinalObservationAsThePolicyDoes) {
  // With normalize_observations the value of a truncated episode's final observation is taken
  // on that observation normalised by the statistics of that step (reset and step observations
  // folded in so far, as VecNormalize), never on the raw one.
  PpoParams p;
  p.n_steps = 12;
  p.batch_size = 8;
  p.gamma = 0.9;
  p.hidden_size = 8;
  p.normalize_observations = true;
  ScriptedEnv env;
  PpoTrainer trainer(2, 1, 2, p);
  trainer.CollectRollout(env);
  // The same network without normalisation: its values are V of what it is handed.
  PpoParams raw_params = p;
  raw_params.normalize_observations = false;
  PpoTrainer raw(2, 1, 2, raw_params);
  raw.SetParameters(trainer.parameters());

  const RolloutBuffer& b = trainer.rollout();
  RunningMeanStd rms = MakeRunningMeanStd(2);
  UpdateRunningMeanStd(env.observed[0], rms);
  int bootstraps = 0;
  for (int t = 0; t < 12; ++t) {
    UpdateRunningMeanStd(env.observed[t + 1], rms);
    if ((t + 1) % 3 != 0) continue;  // env 0 is truncated every third step
    const int row = t * 2;
    const float reward = 1.0f + 0.1f * (t + 1);
    const BatchMatrix final_obs = env.finals[t].row(0);
    BatchMatrix normalised(1, 2);
    NormalizeObservations(rms, final_obs, normalised);
    const float v = raw.PredictValues(normalised)(0);
    EXPECT_NEAR(b.rewards(row), reward + 0.9f * v, 1e-5) << row;
    // The raw final observation (5, ...) is far from its normalised self, so a bootstrap on it
    // would miss by much more than the tolerance.
    const float v_unnormalised = raw.PredictValues(final_obs)(0);
    EXPECT_GT(std::abs(0.9f * (v_unnormalised - v)), 1e-3f) << row;
    ++bootstraps;
  }
  EXPECT_EQ(bootstraps, 4);
}

TEST(PpoTrainerTest, ResetEnvOnNextRolloutResetsAFreshEnv) {
  PendulumVecEnv env(2, 0);
  PpoTrainer trainer(3, 1, 2, SmallParams());
  trainer.CollectRollout(env);  // resets, then 96 steps
  EXPECT_EQ(env.state(0).elapsed_steps, 96);
  trainer.CollectRollout(env);  // goes on
  EXPECT_EQ(env.state(0).elapsed_steps, 192);
  trainer.ResetEnvOnNextRollout();
  trainer.CollectRollout(env);
  EXPECT_EQ(env.state(0).elapsed_steps, 96);
}

TEST(PpoTrainerTest, CollectingAndUpdatingAllocateNothing) {
  PendulumVecEnv env(2, 0);
  PpoTrainer trainer(3, 1, 2, SmallParams(false, true));
  trainer.CollectRollout(env);  // the first call resets the env
  trainer.Update();
  airpilot::testing::AllocationCounter counter;
  trainer.CollectRollout(env);
  trainer.Update();
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace airpilot::agents
