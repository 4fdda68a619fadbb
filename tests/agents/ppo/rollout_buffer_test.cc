#include "agents/ppo/rollout_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace airpilot::agents {
namespace {

// Two envs, three steps, gamma 0.9, lambda 0.8 (so gamma lambda = 0.72).
// Env 0 is truncated at step 1 with V(final observation) = 4: the stored reward becomes
// 2 + 0.9 * 4 = 5.6 and the trace is cut there. Env 1 terminates at step 2, the last step, so
// its last value (10) must not be used.
//   env 0: A2 = 3 + 0.9 * 2.0 - 1.5 = 3.3; A1 = 5.6 - 1.0 = 4.6;
//          A0 = (1 + 0.9 * 1.0 - 0.5) + 0.72 * 4.6 = 4.712
//   env 1: A2 = 2 - 0.7 = 1.3; A1 = (0.5 + 0.9 * 0.7 + 0.3) + 0.72 * 1.3 = 2.366;
//          A0 = (-1 + 0.9 * (-0.3) - 0.2) + 0.72 * 2.366 = 0.23352
TEST(GaeTest, HandComputedTruncationAndTermination) {
  RolloutBuffer b = MakeRolloutBuffer(3, 2, 1, 1);
  const float gamma = 0.9f;
  const float raw_rewards[3][2] = {{1.0f, -1.0f}, {2.0f, 0.5f}, {3.0f, 2.0f}};
  const float values[3][2] = {{0.5f, 0.2f}, {1.0f, -0.3f}, {1.5f, 0.7f}};
  const bool terminated[3][2] = {{false, false}, {false, false}, {false, true}};
  const bool truncated[3][2] = {{false, false}, {true, false}, {false, false}};
  for (int t = 0; t < 3; ++t) {
    for (int e = 0; e < 2; ++e) {
      const int i = t * 2 + e;
      b.values(i) = values[t][e];
      b.dones[i] = terminated[t][e] || truncated[t][e];
      b.rewards(i) =
          BootstrappedReward(raw_rewards[t][e], terminated[t][e], truncated[t][e], 4.0f, gamma);
    }
  }
  EXPECT_FLOAT_EQ(b.rewards(2), 5.6f);
  EXPECT_FLOAT_EQ(b.rewards(5), 2.0f);  // terminated: no bootstrap
  Eigen::VectorXf last_values(2);
  last_values << 2.0f, 10.0f;
  ComputeGae(last_values, gamma, 0.8f, b);
  const float expected[3][2] = {{4.712f, 0.23352f}, {4.6f, 2.366f}, {3.3f, 1.3f}};
  for (int t = 0; t < 3; ++t) {
    for (int e = 0; e < 2; ++e) {
      EXPECT_NEAR(b.advantages(t * 2 + e), expected[t][e], 1e-5) << t << "," << e;
      EXPECT_NEAR(b.returns(t * 2 + e), expected[t][e] + values[t][e], 1e-5);
    }
  }
}

TEST(GaeTest, TerminatedAndTruncatedTogetherIsNotBootstrapped) {
  EXPECT_EQ(BootstrappedReward(1.0f, true, true, 100.0f, 0.9f), 1.0f);
  EXPECT_EQ(BootstrappedReward(1.0f, false, false, 100.0f, 0.9f), 1.0f);
  EXPECT_FLOAT_EQ(BootstrappedReward(1.0f, false, true, 100.0f, 0.9f), 91.0f);
}

TEST(GaeTest, LambdaOneIsTheDiscountedReturn) {
  RolloutBuffer b = MakeRolloutBuffer(4, 1, 1, 1);
  b.rewards << 1, 2, 3, 4;
  b.values << 0.3f, -0.2f, 0.9f, 0.1f;
  Eigen::VectorXf last(1);
  last << 5.0f;
  ComputeGae(last, 0.5f, 1.0f, b);
  EXPECT_NEAR(b.returns(0), 1 + 0.5 * 2 + 0.25 * 3 + 0.125 * 4 + 0.0625 * 5, 1e-5);
  EXPECT_NEAR(b.returns(3), 4 + 0.5 * 5, 1e-6);
}

// GAE written forwards, one env at a time, as the definition reads: A_t = sum over k of
// (gamma lambda)^k delta_{t+k}, up to and including the first done step; V after the last step
// is that env's own last value.
std::vector<double> ReferenceGae(const std::vector<double>& rewards,
                                 const std::vector<double>& values, const std::vector<bool>& dones,
                                 double last_value, double gamma, double lambda) {
  const int n = static_cast<int>(rewards.size());
  std::vector<double> delta(n);
  for (int t = 0; t < n; ++t) {
    const double next = t + 1 < n ? values[t + 1] : last_value;
    delta[t] = rewards[t] + (dones[t] ? 0.0 : gamma * next) - values[t];
  }
  std::vector<double> advantages(n, 0.0);
  for (int t = 0; t < n; ++t) {
    double weight = 1.0;
    for (int k = t; k < n; ++k) {
      advantages[t] += weight * delta[k];
      if (dones[k]) break;
      weight *= gamma * lambda;
    }
  }
  return advantages;
}

// Several envs side by side (row t * n_envs + e): each env's advantages are its own column's
// GAE, with its own last value, and never see a neighbour's values, dones, last value or trace.
// Every env's last step is undone, so each last value counts, and dones fall mid-rollout.
TEST(GaeTest, EachEnvOfManyIsItsOwnColumn) {
  const int n_steps = 7, n_envs = 4;
  const float gamma = 0.95f, lambda = 0.9f;
  RolloutBuffer b = MakeRolloutBuffer(n_steps, n_envs, 1, 1);
  std::vector<std::vector<double>> rewards(n_envs), values(n_envs);
  std::vector<std::vector<bool>> dones(n_envs);
  Eigen::VectorXf last_values(n_envs);
  for (int e = 0; e < n_envs; ++e) {
    last_values(e) = static_cast<float>(3.0 * e - 4.0);
    for (int t = 0; t < n_steps; ++t) {
      const int i = t * n_envs + e;
      // Distinct per env and step, exactly representable as floats.
      b.rewards(i) = static_cast<float>(0.25 * ((5 * t + 3 * e) % 11) - 1.0);
      b.values(i) = static_cast<float>(0.5 * ((7 * t + 2 * e) % 9) - 1.5);
      b.dones[i] = (t == 2 && e == 1) || (t == 4 && e != 1) || (t == 1 && e == 3);
      rewards[e].push_back(b.rewards(i));
      values[e].push_back(b.values(i));
      dones[e].push_back(b.dones[i] != 0);
    }
  }
  ComputeGae(last_values, gamma, lambda, b);
  for (int e = 0; e < n_envs; ++e) {
    const std::vector<double> expected =
        ReferenceGae(rewards[e], values[e], dones[e], last_values(e), gamma, lambda);
    for (int t = 0; t < n_steps; ++t) {
      const int i = t * n_envs + e;
      EXPECT_NEAR(b.advantages(i), expected[t], 1e-5) << "step " << t << ", env " << e;
      EXPECT_NEAR(b.returns(i), expected[t] + values[e][t], 1e-5) << "step " << t << ", env " << e;
    }
  }
}

TEST(ExplainedVarianceTest, PerfectAndConstant) {
  RolloutBuffer b = MakeRolloutBuffer(3, 1, 1, 1);
  b.returns << 1, 2, 3;
  b.values = b.returns;
  EXPECT_DOUBLE_EQ(ExplainedVariance(b), 1.0);
  b.values.setZero();
  EXPECT_DOUBLE_EQ(ExplainedVariance(b), 0.0);
  b.returns.setConstant(2.0f);
  EXPECT_TRUE(std::isnan(ExplainedVariance(b)));
}

}  // namespace
}  // namespace airpilot::agents
