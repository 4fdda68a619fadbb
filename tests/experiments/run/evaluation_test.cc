// The evaluation's summary of hand-made legs: how diverged legs and invalid actions enter the
// means and rates (docs/metrics.md), so that a diverging controller never looks precise; and the
// episodes flown together (EvaluateTogether) against the same episodes flown one by one.
#include "experiments/run/evaluation.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "agents/ppo/ppo_trainer.h"
#include "experiments/config/env_setup.h"
#include "experiments/run/policy_controller.h"

namespace airpilot {
namespace {

LegMetrics Leg(double nav_error_m) {
  LegMetrics l;
  l.nav_error_m = l.final_error_m = nav_error_m;
  return l;
}

LegMetrics DivergedLeg() {
  LegMetrics l = Leg(std::numeric_limits<double>::quiet_NaN());
  l.diverged = true;
  return l;
}

TEST(EvaluationSummaryTest, DivergedLegsAreCountedAndLeftOutOfTheNavigationError) {
  LegMetrics crashed = Leg(3.0);
  crashed.crashed = true;
  LegMetrics invalid = Leg(1.0);
  invalid.invalid_actions = 7;
  const EvaluationSummary s = Summarise({crashed, DivergedLeg(), invalid, DivergedLeg()}, {});
  EXPECT_EQ(s.legs, 4);
  EXPECT_DOUBLE_EQ(s.nav_error_m, 2.0);  // (3 + 1) / 2: the diverged legs are not in it
  EXPECT_DOUBLE_EQ(s.diverged_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.crash_rate, 0.25);
  EXPECT_DOUBLE_EQ(s.invalid_action_rate, 0.25);  // a share of legs, not of actions
  EXPECT_DOUBLE_EQ(s.success_rate, 0.0);
}

TEST(EvaluationSummaryTest, EveryLegDivergedGivesNoNavigationErrorRatherThanZero) {
  const EvaluationSummary s = Summarise({DivergedLeg(), DivergedLeg()}, {0.0, 0.0});
  EXPECT_EQ(s.legs, 2);
  EXPECT_TRUE(std::isnan(s.nav_error_m));
  EXPECT_DOUBLE_EQ(s.diverged_rate, 1.0);
  EXPECT_DOUBLE_EQ(s.crash_rate, 0.0);
  EXPECT_TRUE(std::isnan(Summarise({}, {}).nav_error_m));  // no legs: no error either
}

// An untrained policy of our PPO on short episodes to random targets: legs that settle, and legs
// cut short at different steps, so that episodes drop out of the group one by one.
struct PolicyFixture {
  RunConfig config = ReadRunConfig("", {"task.episode_steps=300", "ppo.seed=3"});
  std::shared_ptr<const QuadrotorModel> model = LoadModel(config.env);
  std::shared_ptr<agents::PpoTrainer> trainer = std::make_shared<agents::PpoTrainer>(
      config.env.task.ObservationSize(), TaskParams::kActionSize, 1, config.ppo);
  int obs_size = config.env.task.ObservationSize();
};

// Every step of every episode: its position and the gains flown.
using Tracks = std::vector<std::vector<std::array<double, 6>>>;
std::function<void(int, const DroneEnv&)> Track(Tracks& tracks) {
  return [&tracks](int k, const DroneEnv& env) {
    if (static_cast<int>(tracks.size()) <= k) tracks.resize(k + 1);
    const PidGains& g = env.task_state().gains;
    const Eigen::Vector3d p = env.position();
    tracks[k].push_back({p.x(), p.y(), p.z(), g.kp, g.ki, g.kd});
  };
}

void ExpectSameLegs(const EvaluationResult& a, const EvaluationResult& b) {
  ASSERT_EQ(a.legs.size(), b.legs.size());
  EXPECT_EQ(a.returns, b.returns);
  for (size_t k = 0; k < a.legs.size(); ++k) {
    const LegMetrics &x = a.legs[k], &y = b.legs[k];
    EXPECT_EQ(x.target, y.target) << k;
    EXPECT_EQ(x.settled, y.settled) << k;
    EXPECT_EQ(x.settling_time_s, y.settling_time_s) << k;
    EXPECT_EQ(x.effective_speed_mps, y.effective_speed_mps) << k;
    EXPECT_EQ(x.nav_error_m, y.nav_error_m) << k;
    EXPECT_EQ(x.final_error_m, y.final_error_m) << k;
    EXPECT_EQ(x.overshoot_m, y.overshoot_m) << k;
    EXPECT_EQ(x.energy_j, y.energy_j) << k;
    EXPECT_EQ(x.max_tilt_deg, y.max_tilt_deg) << k;
    EXPECT_EQ(x.duration_s, y.duration_s) << k;
    EXPECT_EQ(x.crashed, y.crashed) << k;
  }
}

// Our PPO's periodic evaluation flies its episodes together (row by row through the network):
// every leg, return and step is the one the episode flies alone.
TEST(EvaluateTogetherTest, OurPolicyFliesEachEpisodeAsItFliesAlone) {
  PolicyFixture f;
  const PolicyFunction policy = PolicyOf(f.trainer);
  const int episodes = 6;
  Tracks alone, together;
  const EvaluationResult serial = Evaluate(
      f.model, f.config.env,
      [&] { return std::make_unique<PolicyController>(policy, "airpilot", "gains"); }, episodes, 11,
      std::nullopt, Track(alone));
  const EvaluationResult grouped =
      EvaluateTogether(f.model, f.config.env, RowByRow(policy, f.obs_size, 3), episodes, 11,
                       std::nullopt, Track(together));
  ExpectSameLegs(serial, grouped);
  EXPECT_EQ(alone, together);
  // Not a trivial case: the episodes end at different steps, and some legs settle.
  int settled = 0;
  for (const LegMetrics& l : serial.legs) settled += l.settled;
  EXPECT_GT(settled, 0);
  EXPECT_LT(settled, episodes);
}

// One policy call per agent step, on the episodes still flying: all of them at first, fewer as
// they end, never one that has ended.
TEST(EvaluateTogetherTest, OnePolicyCallPerStepForTheEpisodesStillFlying) {
  PolicyFixture f;
  const PolicyFunction policy = PolicyOf(f.trainer);
  std::vector<int> rows;
  const BatchPolicyFunction counted = [&](const float* obs, int n, float* actions) {
    rows.push_back(n);
    RowByRow(policy, f.obs_size, 3)(obs, n, actions);
  };
  Tracks tracks;
  const int episodes = 6;
  EvaluateTogether(f.model, f.config.env, counted, episodes, 11, std::nullopt, Track(tracks));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front(), episodes);
  size_t longest = 0, steps = 0;
  for (const auto& t : tracks) longest = std::max(longest, t.size()), steps += t.size();
  EXPECT_EQ(rows.size(), longest);  // one call per step of the longest episode
  int total = 0;
  for (size_t s = 0; s < rows.size(); ++s) {
    total += rows[s];
    int flying = 0;  // episodes with a step s
    for (const auto& t : tracks) flying += t.size() > s;
    EXPECT_EQ(rows[s], flying) << s;
  }
  EXPECT_EQ(static_cast<size_t>(total), steps);
}

}  // namespace
}  // namespace airpilot
