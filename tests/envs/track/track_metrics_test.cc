// TrackTracker on hand-made error sequences: RMS, max, the error after the first lap, laps
// and the paper reward's on-track lap speed, divergence; and the summary of episodes.
#include "envs/track/track_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot {
namespace {

TEST(TrackTrackerTest, RmsMaxAndTheErrorAfterTheFirstLap) {
  TrackTracker t;
  t.Configure(/*period_s=*/1.0, /*on_track_tolerance_m=*/0.25);
  t.Begin();
  // Ten steps of 0.2 s: errors 1.0 during the first lap (5 steps), 0.1 after it.
  int laps_done = 0;
  for (int k = 1; k <= 10; ++k) {
    const TrackStepEvent e = t.Update(0.2 * k, k <= 5 ? 1.0 : 0.1, 0.5, k == 3 ? 12.0 : 1.0, 2.0);
    laps_done += e.lap_done;
    if (k == 5) {
      EXPECT_TRUE(e.lap_done);
      EXPECT_DOUBLE_EQ(e.lap_speed_mps, 0.0);  // never on track in the first lap
    }
    if (k == 10) {
      EXPECT_TRUE(e.lap_done);
      EXPECT_DOUBLE_EQ(e.lap_speed_mps, 2.5);  // 5 steps x 0.5 m on track, over the 1 s lap
    }
  }
  EXPECT_EQ(laps_done, 2);
  const TrackMetrics m = t.MetricsSoFar(false);
  EXPECT_DOUBLE_EQ(m.rms_error_m, std::sqrt((5 * 1.0 + 5 * 0.01) / 10));
  EXPECT_DOUBLE_EQ(m.max_error_m, 1.0);
  EXPECT_DOUBLE_EQ(m.rms_error_after_first_lap_m, 0.1);
  EXPECT_DOUBLE_EQ(m.on_track_share, 0.5);
  EXPECT_DOUBLE_EQ(m.energy_j, 20.0);
  EXPECT_DOUBLE_EQ(m.max_tilt_deg, 12.0);
  EXPECT_DOUBLE_EQ(m.duration_s, 2.0);
  EXPECT_EQ(m.laps, 2);
  EXPECT_FALSE(m.crashed);
  EXPECT_TRUE(t.MetricsSoFar(true).crashed);
}

TEST(TrackTrackerTest, AnEpisodeWithinItsFirstLapHasNoErrorAfterIt) {
  TrackTracker t;
  t.Configure(10.0, 0.25);
  t.Begin();
  t.Update(0.04, 0.3, 0.01, 0, 0);
  EXPECT_TRUE(std::isnan(t.MetricsSoFar(false).rms_error_after_first_lap_m));
  EXPECT_EQ(t.MetricsSoFar(false).laps, 0);
}

TEST(TrackTrackerTest, ADivergedEpisodeHasNaNErrorsNotZeros) {
  TrackTracker t;
  t.Configure(1.0, 0.25);
  t.Begin();
  t.Update(0.5, 0.2, 0.1, 0, 1);
  t.Diverge(1.0);
  const TrackMetrics m = t.MetricsSoFar(false);
  EXPECT_TRUE(m.diverged);
  EXPECT_TRUE(std::isnan(m.rms_error_m));
  EXPECT_TRUE(std::isnan(m.max_error_m));
  EXPECT_DOUBLE_EQ(m.duration_s, 1.0);
  // Begin forgets it all but the configuration.
  t.Begin();
  t.Update(0.5, 0.2, 0.1, 0, 1);
  EXPECT_FALSE(t.MetricsSoFar(false).diverged);
  EXPECT_DOUBLE_EQ(t.MetricsSoFar(false).rms_error_m, 0.2);
}

TEST(TrackTrackerTest, TheSummaryAveragesErrorsOverEpisodesThatDidNotDiverge) {
  TrackMetrics a, b, c;
  a.rms_error_m = 0.2, a.max_error_m = 0.5, a.rms_error_after_first_lap_m = 0.1, a.energy_j = 10;
  b.rms_error_m = 0.4, b.max_error_m = 0.9, b.energy_j = 20, b.crashed = true;  // no 2nd lap
  c.diverged = true, c.rms_error_m = NAN, c.max_error_m = NAN, c.energy_j = 30;
  c.invalid_actions = 2;
  const TrackSummary s = SummariseTrack({a, b, c}, {1.0, 2.0, 6.0});
  EXPECT_EQ(s.episodes, 3);
  EXPECT_DOUBLE_EQ(s.rms_error_m, 0.3);
  EXPECT_DOUBLE_EQ(s.max_error_m, 0.7);
  EXPECT_DOUBLE_EQ(s.rms_error_after_first_lap_m, 0.1);
  EXPECT_DOUBLE_EQ(s.energy_j, 20.0);
  EXPECT_DOUBLE_EQ(s.crash_share, 1.0 / 3);
  EXPECT_DOUBLE_EQ(s.diverged_share, 1.0 / 3);
  EXPECT_DOUBLE_EQ(s.invalid_action_share, 1.0 / 3);
  EXPECT_DOUBLE_EQ(s.mean_return, 3.0);
  EXPECT_TRUE(std::isnan(SummariseTrack({c}, {}).rms_error_m));
}

}  // namespace
}  // namespace airpilot
