#include "envs/pendulum/pendulum_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "common/errors.h"

namespace airpilot::pendulum {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(AngleNormalizeTest, WrapsLikePythonsFloorModulo) {
  EXPECT_DOUBLE_EQ(AngleNormalize(0.0), 0.0);
  EXPECT_DOUBLE_EQ(AngleNormalize(kPi), -kPi);  // [-pi, pi): pi maps to -pi
  EXPECT_DOUBLE_EQ(AngleNormalize(-kPi), -kPi);
  EXPECT_NEAR(AngleNormalize(1.5 * kPi), -0.5 * kPi, 1e-15);
  EXPECT_NEAR(AngleNormalize(-1.5 * kPi), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(AngleNormalize(7.0), 7.0 - 2 * kPi, 1e-15);
  EXPECT_NEAR(AngleNormalize(-20.0), -20.0 + 6 * kPi, 1e-14);
}

TEST(PendulumStepTest, HandComputedStep) {
  // th = 1, th_dot = 0.5, u = 1.5, g = 10:
  // reward = -(1 + 0.1 * 0.25 + 0.001 * 2.25) = -1.02725
  // th_dot' = 0.5 + (15 sin 1 + 3 * 1.5) * 0.05, th' = 1 + 0.05 th_dot'.
  PendulumState s;
  s.theta = 1.0;
  s.theta_dot = 0.5;
  const double r = StepPendulum(10.0, 1.5, s);
  EXPECT_DOUBLE_EQ(r, -1.02725);
  const double th_dot = 0.5 + (15.0 * std::sin(1.0) + 4.5) * 0.05;
  EXPECT_NEAR(th_dot, 1.35610324, 1e-8);
  EXPECT_DOUBLE_EQ(s.theta_dot, th_dot);
  EXPECT_DOUBLE_EQ(s.theta, 1.0 + th_dot * 0.05);
  EXPECT_EQ(s.elapsed_steps, 1);
}

TEST(PendulumStepTest, TorqueIsClippedInDynamicsAndReward) {
  PendulumState a, b;
  a.theta = b.theta = 0.3;
  a.theta_dot = b.theta_dot = -0.2;
  const double ra = StepPendulum(10.0, 5.0, a);
  const double rb = StepPendulum(10.0, 2.0, b);
  EXPECT_EQ(ra, rb);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.theta_dot, b.theta_dot);
  PendulumState c;
  c.theta = 0.3;
  c.theta_dot = -0.2;
  // The reward is of the state before the step, with u = -2 after clipping.
  EXPECT_NEAR(StepPendulum(10.0, -7.0, c), -(0.09 + 0.1 * 0.04 + 0.001 * 4.0), 1e-15);
}

TEST(PendulumStepTest, SpeedIsClippedBeforeTheAngleUpdate) {
  PendulumState s;
  s.theta = kPi / 2;
  s.theta_dot = 7.9;
  StepPendulum(10.0, 2.0, s);  // 7.9 + (15 + 6) * 0.05 = 8.95 -> 8
  EXPECT_EQ(s.theta_dot, 8.0);
  EXPECT_DOUBLE_EQ(s.theta, kPi / 2 + 8.0 * 0.05);
  s.theta_dot = -7.99;
  s.theta = -kPi / 2;
  StepPendulum(10.0, -2.0, s);
  EXPECT_EQ(s.theta_dot, -8.0);
}

TEST(PendulumStepTest, RewardUsesTheNormalisedAngle) {
  PendulumState s;
  s.theta = 2 * kPi + 0.1;
  s.theta_dot = 0.0;
  EXPECT_NEAR(StepPendulum(10.0, 0.0, s), -0.01, 1e-12);
}

TEST(PendulumVecEnvTest, ObservationIsCosSinSpeed) {
  PendulumVecEnv env(1, 0);
  env.SetState(0, 0.7, -1.25);
  EXPECT_FLOAT_EQ(env.observations()(0, 0), static_cast<float>(std::cos(0.7)));
  EXPECT_FLOAT_EQ(env.observations()(0, 1), static_cast<float>(std::sin(0.7)));
  EXPECT_FLOAT_EQ(env.observations()(0, 2), -1.25f);
  EXPECT_EQ(env.observation_size(), 3);
  EXPECT_EQ(env.action_size(), 1);
  EXPECT_TRUE(env.spec().HasActionBounds());
  EXPECT_EQ(env.spec().action_low[0], -2.0f);
  EXPECT_EQ(env.spec().action_high[0], 2.0f);
  EXPECT_EQ(env.spec().max_episode_steps, 200);
  EXPECT_EQ(env.spec().dtype, core::Dtype::kFloat32);
}

TEST(PendulumVecEnvTest, StepMatchesTheStateFunctions) {
  PendulumVecEnv env(2, 4);
  env.Reset();
  PendulumState copy0 = env.state(0), copy1 = env.state(1);
  BatchMatrix actions(2, 1);
  actions << 0.75f, -3.0f;
  env.Step(actions);
  const double r0 = StepPendulum(10.0, 0.75f, copy0);
  const double r1 = StepPendulum(10.0, -3.0f, copy1);
  EXPECT_EQ(env.rewards()(0), static_cast<float>(r0));
  EXPECT_EQ(env.rewards()(1), static_cast<float>(r1));
  EXPECT_EQ(env.state(0).theta, copy0.theta);
  EXPECT_EQ(env.state(1).theta_dot, copy1.theta_dot);
}

TEST(PendulumVecEnvTest, TruncatesAfter200StepsKeepsTheFinalObservationAndResets) {
  PendulumVecEnv env(3, 0);
  env.Reset();
  const BatchMatrix zero = BatchMatrix::Zero(3, 1);
  for (int t = 1; t < 200; ++t) {
    env.Step(zero);
    for (int i = 0; i < 3; ++i) {
      ASSERT_FALSE(env.truncated()[i]) << t;
      ASSERT_FALSE(env.terminated()[i]);
    }
  }
  PendulumState before = env.state(1);
  env.Step(zero);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(env.truncated()[i]);
    EXPECT_FALSE(env.terminated()[i]);
    EXPECT_EQ(env.state(i).elapsed_steps, 0);
  }
  StepPendulum(10.0, 0.0, before);
  float expected[3];
  PendulumObservation(before, expected);
  EXPECT_EQ(env.final_observations()(1, 0), expected[0]);
  EXPECT_EQ(env.final_observations()(1, 2), expected[2]);
  // The observation is the new episode's first one.
  float fresh[3];
  PendulumObservation(env.state(1), fresh);
  EXPECT_EQ(env.observations()(1, 2), fresh[2]);
  EXPECT_NE(env.observations()(1, 2), expected[2]);
}

TEST(PendulumVecEnvTest, EnvISeededSeedPlusI) {
  PendulumVecEnv pair(2, 5), single(1, 6);
  pair.Reset();
  single.Reset();
  EXPECT_EQ(pair.state(1).theta, single.state(0).theta);
  EXPECT_EQ(pair.state(1).theta_dot, single.state(0).theta_dot);
  EXPECT_NE(pair.state(0).theta, pair.state(1).theta);
}

TEST(PendulumVecEnvTest, ResetDrawsFromGymnasiumsRanges) {
  PendulumVecEnv env(500, 0);
  env.Reset();
  double mean_th = 0.0, max_th = 0.0, max_dot = 0.0;
  for (int i = 0; i < 500; ++i) {
    const double th = env.state(i).theta, dot = env.state(i).theta_dot;
    EXPECT_GE(th, -kPi);
    EXPECT_LT(th, kPi);
    EXPECT_GE(dot, -1.0);
    EXPECT_LT(dot, 1.0);
    mean_th += th / 500;
    max_th = std::max(max_th, std::abs(th));
    max_dot = std::max(max_dot, std::abs(dot));
  }
  EXPECT_NEAR(mean_th, 0.0, 0.3);
  EXPECT_GT(max_th, 3.0);
  EXPECT_GT(max_dot, 0.95);
}

TEST(PendulumVecEnvTest, SaveLoadContinuesBitForBit) {
  PendulumVecEnv a(2, 3);
  a.Reset();
  BatchMatrix actions(2, 1);
  actions << 1.0f, -0.5f;
  for (int t = 0; t < 150; ++t) a.Step(actions);
  std::stringstream s;
  a.WriteState(s);
  PendulumVecEnv b(2, 77);
  b.ReadState(s);
  EXPECT_EQ(b.observations(), a.observations());
  for (int t = 0; t < 300; ++t) {  // crosses a truncation and reset
    a.Step(actions);
    b.Step(actions);
    ASSERT_EQ(a.observations(), b.observations()) << t;
    ASSERT_EQ(a.rewards(), b.rewards());
  }
}

TEST(PendulumVecEnvTest, LoadRejectsTruncatedAndForeignStates) {
  PendulumVecEnv a(2, 3);
  std::ostringstream out;
  a.WriteState(out);
  const std::string bytes = out.str();
  PendulumVecEnv b(2, 3);
  std::istringstream cut(bytes.substr(0, bytes.size() - 1));
  EXPECT_THROW(b.ReadState(cut), std::runtime_error);
  PendulumVecEnv c(3, 3);
  std::istringstream other(bytes);
  EXPECT_THROW(c.ReadState(other), std::runtime_error);
  std::istringstream junk(std::string(64, 'z'));
  EXPECT_THROW(b.ReadState(junk), std::runtime_error);
}

TEST(PendulumVecEnvTest, RejectsBadActionShapesAndParams) {
  PendulumVecEnv env(2, 0);
  EXPECT_THROW(env.Step(BatchMatrix::Zero(3, 1)), std::logic_error);
  EXPECT_THROW(env.Step(BatchMatrix::Zero(2, 2)), std::logic_error);
  PendulumParams p;
  p.num_envs = 0;
  EXPECT_THROW(PendulumVecEnv{p}, airpilot::BadInputError);
  p = PendulumParams();
  p.max_episode_steps = 0;
  p.g = -1.0;
  const auto errors = p.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].key, "g");
  EXPECT_EQ(errors[1].key, "max_episode_steps");
}

TEST(PendulumVecEnvTest, DefaultsAreGymnasiums) {
  const PendulumParams p;
  EXPECT_EQ(p.g, 10.0);
  EXPECT_EQ(p.max_episode_steps, 200);
  EXPECT_EQ(kMaxSpeed, 8.0);
  EXPECT_EQ(kMaxTorque, 2.0);
  EXPECT_EQ(kDt, 0.05);
  EXPECT_EQ(kMass, 1.0);
  EXPECT_EQ(kLength, 1.0);
  EXPECT_TRUE(p.Validate().empty());
}

}  // namespace
}  // namespace airpilot::pendulum
