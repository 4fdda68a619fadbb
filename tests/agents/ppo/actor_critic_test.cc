#include "agents/ppo/actor_critic.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot::agents {
namespace {

ActorCriticShape Shape(bool shared) {
  ActorCriticShape s;
  s.observation_size = 3;
  s.action_size = 3;
  s.hidden_size = 64;
  s.hidden_layers = 2;
  s.shared_trunk = shared;
  return s;
}

TEST(ActorCriticTest, SharedTrunkLayoutHasOneNetWithBothHeads) {
  const ActorCriticLayout l = MakeActorCriticLayout(Shape(true));
  EXPECT_EQ(l.policy.output_size, 4);  // 3 means + value
  EXPECT_TRUE(l.value.layers.empty());
  EXPECT_EQ(l.parameter_count, (3 * 64 + 64) + (64 * 64 + 64) + (64 * 4 + 4) + 3);
  EXPECT_EQ(l.log_std_offset, l.parameter_count - 3);
}

TEST(ActorCriticTest, SeparateNetsLayout) {
  const ActorCriticLayout l = MakeActorCriticLayout(Shape(false));
  const int trunk = (3 * 64 + 64) + (64 * 64 + 64);
  EXPECT_EQ(l.policy.parameter_count, trunk + 64 * 3 + 3);
  EXPECT_EQ(l.value.parameter_offset, l.policy.parameter_count);
  EXPECT_EQ(l.value.parameter_count, trunk + 64 + 1);
  EXPECT_EQ(l.parameter_count, l.policy.parameter_count + l.value.parameter_count + 3);
}

// The heads' gains decide how SB3's PPO starts: a near-zero mean and an O(1) value.
TEST(ActorCriticTest, InitGivesSb3Gains) {
  for (bool shared : {true, false}) {
    const ActorCriticLayout l = MakeActorCriticLayout(Shape(shared));
    Eigen::VectorXf p = Eigen::VectorXf::Constant(l.parameter_count, 5.0f);
    Rng rng(1);
    InitActorCritic(l, -0.5, {0.0, 0.0, 0.0}, rng, p.data());
    const nn::DenseLayer& head = l.policy.layers.back();
    const Eigen::Map<const nn::Batch<float>> w(p.data() + head.weight_offset, head.outputs,
                                               head.inputs);
    const Eigen::MatrixXd pi = w.topRows(3).cast<double>();
    EXPECT_TRUE((pi * pi.transpose()).isApprox(1e-4 * Eigen::MatrixXd::Identity(3, 3), 1e-5));
    const nn::DenseLayer& vhead = shared ? head : l.value.layers.back();
    const Eigen::Map<const nn::Batch<float>> wv(p.data() + vhead.weight_offset, vhead.outputs,
                                                vhead.inputs);
    EXPECT_NEAR(wv.row(vhead.outputs - 1).cast<double>().norm(), 1.0, 1e-5);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(p(l.log_std_offset + j), -0.5f);
    for (int k = 0; k < head.outputs; ++k) EXPECT_EQ(p(head.bias_offset + k), 0.0f);
  }
}

// ppo.initial_action: the first policy's mean sits near it for any observation (the head's
// weights are 0.01-scaled), and the value head is untouched.
TEST(ActorCriticTest, InitialActionSetsTheStartingMean) {
  for (bool shared : {true, false}) {
    const ActorCriticLayout l = MakeActorCriticLayout(Shape(shared));
    Eigen::VectorXf p(l.parameter_count);
    Rng rng(3);
    InitActorCritic(l, 0.0, {-1.0, 0.5, 1.0}, rng, p.data());
    const nn::DenseLayer& vhead = shared ? l.policy.layers.back() : l.value.layers.back();
    EXPECT_EQ(p(vhead.bias_offset + vhead.outputs - 1), 0.0f);
    nn::Batch<float> obs = nn::Batch<float>::Random(4, 3) * 5.0f;
    ActorCriticWorkspace<float> ws = MakeActorCriticWorkspace<float>(l, 4);
    ActorCriticForward<float>(l, p.data(), obs, ws);
    for (int r = 0; r < 4; ++r) {
      EXPECT_NEAR(ActionMeans(l, ws, 4)(r, 0), -1.0, 0.1);
      EXPECT_NEAR(ActionMeans(l, ws, 4)(r, 1), 0.5, 0.1);
      EXPECT_NEAR(ActionMeans(l, ws, 4)(r, 2), 1.0, 0.1);
    }
  }
}

TEST(ActorCriticTest, ForwardViewsMeansAndValues) {
  for (bool shared : {true, false}) {
    const ActorCriticLayout l = MakeActorCriticLayout(Shape(shared));
    Eigen::VectorXf p(l.parameter_count);
    Rng rng(2);
    InitActorCritic(l, 0.0, {0.0, 0.0, 0.0}, rng, p.data());
    // A value bias of 3 shows in Values; a mean bias of -1 on action 2 in ActionMeans.
    const nn::DenseLayer& vhead = shared ? l.policy.layers.back() : l.value.layers.back();
    p(vhead.bias_offset + vhead.outputs - 1) = 3.0f;
    p(l.policy.layers.back().bias_offset + 2) = -1.0f;
    nn::Batch<float> obs = nn::Batch<float>::Zero(2, 3);
    ActorCriticWorkspace<float> ws = MakeActorCriticWorkspace<float>(l, 4);
    ActorCriticForward<float>(l, p.data(), obs, ws);
    EXPECT_EQ(ActionMeans(l, ws, 2).cols(), 3);
    EXPECT_FLOAT_EQ(ActionMeans(l, ws, 2)(1, 2), -1.0f);
    EXPECT_FLOAT_EQ(Values(l, ws, 2)(0), 3.0f);
    EXPECT_FLOAT_EQ(Values(l, ws, 2)(1), 3.0f);
  }
}

TEST(GaussianTest, LogProbMatchesTheClosedForm) {
  const double a[2] = {0.3, -1.0};
  const double mu[2] = {0.1, 0.5};
  const double log_std[2] = {-0.2, 0.4};
  double expected = 0.0;
  for (int j = 0; j < 2; ++j) {
    const double s = std::exp(log_std[j]);
    expected +=
        std::log(std::exp(-0.5 * std::pow((a[j] - mu[j]) / s, 2)) / (s * std::sqrt(2.0 * M_PI)));
  }
  EXPECT_NEAR(DiagGaussianLogProb(a, mu, log_std, 2), expected, 1e-12);
  // The precomputed-constants form is the same arithmetic.
  const double inv_var[2] = {GaussianInverseVariance(log_std[0]),
                             GaussianInverseVariance(log_std[1])};
  EXPECT_EQ(DiagGaussianLogProb(a, mu, inv_var, GaussianLogNormalizer(log_std, 2), 2),
            DiagGaussianLogProb(a, mu, log_std, 2));
}

TEST(GaussianTest, LogProbGradientsMatchFiniteDifferences) {
  // The loss uses d logp / d mu = (a - mu) / sigma^2 and d logp / d log_std = (a - mu)^2 /
  // sigma^2 - 1; check both against central differences.
  const double a[3] = {0.3, -1.0, 2.0};
  double mu[3] = {0.1, 0.5, 1.5};
  double log_std[3] = {-0.2, 0.4, 0.0};
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    const double sigma2 = std::exp(2 * log_std[j]);
    const double d = a[j] - mu[j];
    mu[j] += h;
    const double up = DiagGaussianLogProb(a, mu, log_std, 3);
    mu[j] -= 2 * h;
    const double down = DiagGaussianLogProb(a, mu, log_std, 3);
    mu[j] += h;
    EXPECT_NEAR((up - down) / (2 * h), d / sigma2, 1e-8);
    log_std[j] += h;
    const double up_s = DiagGaussianLogProb(a, mu, log_std, 3);
    log_std[j] -= 2 * h;
    const double down_s = DiagGaussianLogProb(a, mu, log_std, 3);
    log_std[j] += h;
    EXPECT_NEAR((up_s - down_s) / (2 * h), d * d / sigma2 - 1.0, 1e-8);
  }
}

TEST(GaussianTest, EntropyIsTheClosedForm) {
  const double log_std[2] = {0.0, 1.0};
  EXPECT_NEAR(DiagGaussianEntropy(log_std, 2), 2 * 0.5 * std::log(2 * M_PI * M_E) + 1.0, 1e-12);
}

}  // namespace
}  // namespace airpilot::agents
