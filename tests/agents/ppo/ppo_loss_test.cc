#include "agents/ppo/ppo_loss.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "agents/nn/adam.h"
#include "agents/nn/gradient_clipping.h"
#include "tests/support/allocation_counter.h"

namespace airpilot::agents {
namespace {

using nn::Batch;
using nn::Vector;

// A small actor-critic, parameters moved away from the init so that every part has gradient,
// and a minibatch whose old log-probs put the ratios on both sides of the clip range.
struct Problem {
  ActorCriticLayout layout;
  Vector<double> params;
  Batch<double> obs, actions;
  Vector<double> old_log_probs, advantages, returns;
};

Problem MakeProblem(bool shared, int n = 12) {
  ActorCriticShape shape;
  shape.observation_size = 3;
  shape.action_size = 2;
  shape.hidden_size = 6;
  shape.hidden_layers = 2;
  shape.shared_trunk = shared;
  Problem p;
  p.layout = MakeActorCriticLayout(shape);
  Rng rng(shared ? 5 : 6);
  Eigen::VectorXf init(p.layout.parameter_count);
  InitActorCritic(p.layout, -0.3, {0.0, 0.0, 0.0}, rng, init.data());
  p.params = init.cast<double>();
  for (int k = 0; k < p.params.size(); ++k) p.params(k) += 0.3 * rng.Normal();
  p.obs.resize(n, 3);
  p.actions.resize(n, 2);
  p.advantages.resize(n);
  p.returns.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) p.obs(i, j) = rng.Normal();
    for (int j = 0; j < 2; ++j) p.actions(i, j) = rng.Normal();
    p.advantages(i) = rng.Normal() + 0.2;
    p.returns(i) = rng.Normal();
  }
  // Old log-probs = current - log(target ratio); targets stay clear of 1 +- 0.2.
  ActorCriticWorkspace<double> ws = MakeActorCriticWorkspace<double>(p.layout, n);
  ActorCriticForward<double>(p.layout, p.params.data(), p.obs, ws);
  const double targets[6] = {0.5, 0.7, 0.95, 1.05, 1.4, 1.7};
  p.old_log_probs.resize(n);
  const double* log_std = p.params.data() + p.layout.log_std_offset;
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVectorXd mean = ActionMeans(p.layout, ws, n).row(i);
    p.old_log_probs(i) = DiagGaussianLogProb(p.actions.row(i).data(), mean.data(), log_std, 2) -
                         std::log(targets[i % 6]);
  }
  return p;
}

PpoLossCoefficients Coefficients() {
  PpoLossCoefficients c;
  c.clip_range = 0.2;
  c.ent_coef = 0.01;
  c.vf_coef = 0.5;
  c.normalize_advantage = true;
  return c;
}

double Loss(const Problem& p, const Vector<double>& params, const PpoLossCoefficients& c) {
  PpoLossWorkspace<double> ws =
      MakePpoLossWorkspace<double>(p.layout, static_cast<int>(p.obs.rows()));
  return PpoLossAndGradient<double>(p.layout, params.data(), p.obs, p.actions, p.old_log_probs,
                                    p.advantages, p.returns, c, ws, nullptr)
      .loss;
}

class PpoLossGradientTest : public ::testing::TestWithParam<bool> {};

TEST_P(PpoLossGradientTest, WholeLossGradientMatchesFiniteDifferences) {
  const Problem p = MakeProblem(GetParam());
  const PpoLossCoefficients c = Coefficients();
  PpoLossWorkspace<double> ws = MakePpoLossWorkspace<double>(p.layout, 16);
  Vector<double> grad(p.params.size());
  const PpoLossStats stats =
      PpoLossAndGradient<double>(p.layout, p.params.data(), p.obs, p.actions, p.old_log_probs,
                                 p.advantages, p.returns, c, ws, grad.data());
  // Both branches of the clipped surrogate are exercised.
  EXPECT_GT(stats.clip_fraction, 0.2);
  EXPECT_LT(stats.clip_fraction, 0.8);
  const double h = 1e-6;
  for (int k = 0; k < p.params.size(); ++k) {
    Vector<double> plus = p.params, minus = p.params;
    plus(k) += h;
    minus(k) -= h;
    const double fd = (Loss(p, plus, c) - Loss(p, minus, c)) / (2 * h);
    EXPECT_NEAR(grad(k), fd, 1e-6 * (1.0 + std::abs(fd))) << "parameter " << k;
  }
}

TEST_P(PpoLossGradientTest, LossIsSb3sFormula) {
  const Problem p = MakeProblem(GetParam());
  const PpoLossCoefficients c = Coefficients();
  const int n = static_cast<int>(p.obs.rows());
  PpoLossWorkspace<double> ws = MakePpoLossWorkspace<double>(p.layout, n);
  const PpoLossStats stats =
      PpoLossAndGradient<double>(p.layout, p.params.data(), p.obs, p.actions, p.old_log_probs,
                                 p.advantages, p.returns, c, ws, nullptr);
  // Recomputed the plain way from the network outputs.
  ActorCriticWorkspace<double> net = MakeActorCriticWorkspace<double>(p.layout, n);
  ActorCriticForward<double>(p.layout, p.params.data(), p.obs, net);
  const double* log_std = p.params.data() + p.layout.log_std_offset;
  const double mean_a = p.advantages.mean();
  const double std_a = std::sqrt((p.advantages.array() - mean_a).square().sum() / (n - 1));
  double pg = 0, vf = 0, kl = 0;
  int clipped = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVectorXd mean = ActionMeans(p.layout, net, n).row(i);
    const double logp = DiagGaussianLogProb(p.actions.row(i).data(), mean.data(), log_std, 2);
    const double r = std::exp(logp - p.old_log_probs(i));
    const double adv = (p.advantages(i) - mean_a) / (std_a + 1e-8);
    pg += std::min(adv * r, adv * std::clamp(r, 0.8, 1.2));
    vf += std::pow(p.returns(i) - Values(p.layout, net, n)(i), 2);
    kl += (r - 1) - (logp - p.old_log_probs(i));
    clipped += std::abs(r - 1) > 0.2;
  }
  const double entropy = DiagGaussianEntropy(log_std, 2);
  EXPECT_NEAR(stats.policy_loss, -pg / n, 1e-12);
  EXPECT_NEAR(stats.value_loss, vf / n, 1e-12);
  EXPECT_NEAR(stats.entropy_loss, -entropy, 1e-12);
  EXPECT_NEAR(stats.loss, -pg / n + 0.01 * -entropy + 0.5 * vf / n, 1e-12);
  EXPECT_NEAR(stats.approx_kl, kl / n, 1e-12);
  EXPECT_DOUBLE_EQ(stats.clip_fraction, static_cast<double>(clipped) / n);
}

TEST_P(PpoLossGradientTest, FloatGradientAgreesWithDouble) {
  const Problem p = MakeProblem(GetParam());
  const PpoLossCoefficients c = Coefficients();
  PpoLossWorkspace<double> wsd = MakePpoLossWorkspace<double>(p.layout, 12);
  PpoLossWorkspace<float> wsf = MakePpoLossWorkspace<float>(p.layout, 12);
  Vector<double> gd(p.params.size());
  Vector<float> gf(p.params.size());
  const Vector<float> pf = p.params.cast<float>();
  const double ld =
      PpoLossAndGradient<double>(p.layout, p.params.data(), p.obs, p.actions, p.old_log_probs,
                                 p.advantages, p.returns, c, wsd, gd.data())
          .loss;
  const Batch<float> obs = p.obs.cast<float>(), actions = p.actions.cast<float>();
  const Vector<float> old = p.old_log_probs.cast<float>(), adv = p.advantages.cast<float>(),
                      ret = p.returns.cast<float>();
  const double lf =
      PpoLossAndGradient<float>(p.layout, pf.data(), obs, actions, old, adv, ret, c, wsf, gf.data())
          .loss;
  EXPECT_NEAR(lf, ld, 1e-5 * (1 + std::abs(ld)));
  EXPECT_LT((gf.cast<double>() - gd).cwiseAbs().maxCoeff(), 1e-4 * (1 + gd.cwiseAbs().maxCoeff()));
}

INSTANTIATE_TEST_SUITE_P(Trunk, PpoLossGradientTest, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Shared" : "Separate"; });

TEST(PpoLossTest, RatioOneGivesTheAdvantageGradientAndNoClipping) {
  Problem p = MakeProblem(true);
  // Old log-probs equal to the current ones: ratio 1, nothing clipped, KL 0.
  ActorCriticWorkspace<double> net = MakeActorCriticWorkspace<double>(p.layout, 12);
  ActorCriticForward<double>(p.layout, p.params.data(), p.obs, net);
  const double* log_std = p.params.data() + p.layout.log_std_offset;
  for (int i = 0; i < 12; ++i) {
    const Eigen::RowVectorXd mean = ActionMeans(p.layout, net, 12).row(i);
    p.old_log_probs(i) = DiagGaussianLogProb(p.actions.row(i).data(), mean.data(), log_std, 2);
  }
  PpoLossWorkspace<double> ws = MakePpoLossWorkspace<double>(p.layout, 12);
  const PpoLossStats s =
      PpoLossAndGradient<double>(p.layout, p.params.data(), p.obs, p.actions, p.old_log_probs,
                                 p.advantages, p.returns, Coefficients(), ws, nullptr);
  EXPECT_EQ(s.clip_fraction, 0.0);
  EXPECT_NEAR(s.approx_kl, 0.0, 1e-15);
  // Normalised advantages have mean zero, so the surrogate is zero at ratio 1.
  EXPECT_NEAR(s.policy_loss, 0.0, 1e-12);
}

// The hot path: forward, backward, clipping and Adam on a minibatch of 64 allocate nothing.
TEST(PpoLossTest, MinibatchUpdateAllocatesNothing) {
  for (bool shared : {true, false}) {
    ActorCriticShape shape;
    shape.observation_size = 3;
    shape.action_size = 3;
    shape.shared_trunk = shared;
    const ActorCriticLayout layout = MakeActorCriticLayout(shape);
    Rng rng(1);
    Eigen::VectorXf params(layout.parameter_count);
    InitActorCritic(layout, 0.0, {0.0, 0.0, 0.0}, rng, params.data());
    const Batch<float> obs = Batch<float>::Random(64, 3), actions = Batch<float>::Random(64, 3);
    const Eigen::VectorXf old = Eigen::VectorXf::Constant(64, -2.7f);
    const Eigen::VectorXf adv = Eigen::VectorXf::Random(64), ret = Eigen::VectorXf::Random(64);
    PpoLossWorkspace<float> ws = MakePpoLossWorkspace<float>(layout, 64);
    Eigen::VectorXf grad(layout.parameter_count);
    nn::AdamState adam = nn::MakeAdamState(layout.parameter_count);
    const nn::AdamParams adam_params;
    const PpoLossCoefficients c;
    airpilot::testing::AllocationCounter counter;
    for (int rep = 0; rep < 3; ++rep) {
      PpoLossAndGradient<float>(layout, params.data(), obs.topRows(50 + rep),
                                actions.topRows(50 + rep), old.head(50 + rep), adv.head(50 + rep),
                                ret.head(50 + rep), c, ws, grad.data());
      nn::ClipGradientNorm(grad, 0.5);
      nn::AdamStep(adam_params, grad, adam, params);
    }
    EXPECT_EQ(counter.count(), 0) << (shared ? "shared" : "separate");
  }
}

}  // namespace
}  // namespace airpilot::agents
