// The tracking reward variants on hand-made step summaries.
#include "envs/track/track_reward.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot {
namespace {

TEST(TrackRewardTest, TrackingPenalisesTheErrorEveryStep) {
  RewardParams reward;
  TrackParams track;
  track.error_weight = 2.0;
  TrackStepSummary s;
  s.error_m = 0.5;
  s.dt = 0.04;
  EXPECT_DOUBLE_EQ(ComputeTrackReward(reward, track, TrackRewardVariant::kTracking, s),
                   -2.0 * 0.5 * 0.04);
  s.lap_done = true;  // laps earn nothing in this variant
  s.lap_speed_mps = 1.0;
  EXPECT_DOUBLE_EQ(ComputeTrackReward(reward, track, TrackRewardVariant::kTracking, s), -0.04);
}

TEST(TrackRewardTest, PaperRewardsEachLapByEq10OnItsOnTrackSpeed) {
  RewardParams reward;  // settle_scale 10
  TrackParams track;
  TrackStepSummary s;
  s.error_m = 3.0;  // the error itself is not penalised
  EXPECT_DOUBLE_EQ(ComputeTrackReward(reward, track, TrackRewardVariant::kPaper, s), 0.0);
  s.lap_done = true;
  s.lap_speed_mps = 0.7;
  EXPECT_DOUBLE_EQ(ComputeTrackReward(reward, track, TrackRewardVariant::kPaper, s),
                   10.0 * std::exp(0.7));
}

TEST(TrackRewardTest, BothVariantsKeepTheTiltAndCrashPenalties) {
  RewardParams reward;  // tilt_limit 30 deg, tilt_penalty 10
  reward.crash_penalty = 5.0;
  TrackParams track;
  TrackStepSummary s;
  s.max_tilt_deg = 31.0;
  s.crashed = true;
  EXPECT_DOUBLE_EQ(ComputeTrackReward(reward, track, TrackRewardVariant::kPaper, s), -15.0);
  EXPECT_DOUBLE_EQ(ComputeTrackReward(reward, track, TrackRewardVariant::kTracking, s), -15.0);
  s.max_tilt_deg = 30.0;  // at the limit is not beyond it
  EXPECT_DOUBLE_EQ(ComputeTrackReward(reward, track, TrackRewardVariant::kPaper, s), -5.0);
}

}  // namespace
}  // namespace airpilot
