#include "envs/core/episode_tally.h"

#include <gtest/gtest.h>

namespace airpilot::core {
namespace {

TEST(EpisodeTallyTest, SumsRewardsAndCountsSteps) {
  EpisodeTally tally;
  EXPECT_EQ(tally.episode_return, 0.0);
  EXPECT_EQ(tally.length, 0);
  tally.Add(1.5);
  tally.Add(-0.25);
  tally.Add(0.0);
  EXPECT_DOUBLE_EQ(tally.episode_return, 1.25);
  EXPECT_EQ(tally.length, 3);
}

TEST(EpisodeTallyTest, TakeAndClearHandsBackTheEpisodeAndStartsANewOne) {
  EpisodeTally tally;
  tally.Add(2.0);
  tally.Add(3.0);
  const EpisodeTally done = tally.TakeAndClear();
  EXPECT_DOUBLE_EQ(done.episode_return, 5.0);
  EXPECT_EQ(done.length, 2);
  EXPECT_EQ(tally.episode_return, 0.0);
  EXPECT_EQ(tally.length, 0);
  tally.Add(-1.0);
  EXPECT_DOUBLE_EQ(tally.episode_return, -1.0);
  EXPECT_EQ(tally.length, 1);
}

}  // namespace
}  // namespace airpilot::core
