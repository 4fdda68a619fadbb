#include "envs/reward.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot {
namespace {

StepSummary Quiet() {
  StepSummary s;
  s.distance_before = 3.0;
  s.distance_after = 2.9;
  s.max_tilt_deg = 5.0;
  s.energy_j = 20.0;
  s.dt = 0.04;
  return s;
}

RewardParams Variant(const std::string& name) {
  RewardParams p;
  p.variant = name;
  return p;
}

TEST(RewardTest, PaperRewardIsZeroUntilASettleThenTenExpEffectiveSpeed) {
  const RewardParams p = Variant("paper");
  EXPECT_DOUBLE_EQ(ComputeReward(p, Quiet()), 0.0);
  StepSummary s = Quiet();
  s.settled = true;
  s.effective_speed = 0.92;
  EXPECT_DOUBLE_EQ(ComputeReward(p, s), 10.0 * std::exp(0.92));  // Eq. 10
}

TEST(RewardTest, LargeAnglesArePenalisedInEveryVariant) {
  for (const char* v : {"paper", "dense", "energy", "precision"}) {
    const RewardParams p = Variant(v);
    StepSummary calm = Quiet();
    StepSummary tilted = Quiet();
    tilted.max_tilt_deg = 31.0;
    EXPECT_DOUBLE_EQ(ComputeReward(p, calm) - ComputeReward(p, tilted), p.tilt_penalty) << v;
  }
}

TEST(RewardTest, TiltExactlyAtTheLimitIsNotPenalised) {
  // "Beyond" the limit: at 30 degrees the step is free, the next representable tilt above is not.
  const RewardParams p = Variant("paper");
  StepSummary at = Quiet();
  at.max_tilt_deg = p.tilt_limit;
  EXPECT_DOUBLE_EQ(ComputeReward(p, at), 0.0);
  StepSummary beyond = Quiet();
  beyond.max_tilt_deg = std::nextafter(p.tilt_limit, 90.0);
  EXPECT_DOUBLE_EQ(ComputeReward(p, beyond), -p.tilt_penalty);
}

TEST(RewardTest, DenseRewardsProgress) {
  const RewardParams p = Variant("dense");
  EXPECT_NEAR(ComputeReward(p, Quiet()), p.progress_weight * 0.1, 1e-12);
  StepSummary away = Quiet();
  away.distance_after = 3.2;
  EXPECT_LT(ComputeReward(p, away), 0.0);
}

TEST(RewardTest, EnergyPenalisesWork) {
  const RewardParams p = Variant("energy");
  EXPECT_NEAR(ComputeReward(p, Quiet()), -p.energy_weight * 20.0, 1e-12);
}

TEST(RewardTest, PrecisionPenalisesDistanceOverTime) {
  const RewardParams p = Variant("precision");
  EXPECT_NEAR(ComputeReward(p, Quiet()), -p.distance_weight * 2.9 * 0.04, 1e-12);
}

TEST(RewardTest, CrashPenaltyAppliesOnce) {
  RewardParams p = Variant("paper");
  p.crash_penalty = 50.0;
  StepSummary s = Quiet();
  s.crashed = true;
  EXPECT_DOUBLE_EQ(ComputeReward(p, s), -50.0);
}

}  // namespace
}  // namespace airpilot
