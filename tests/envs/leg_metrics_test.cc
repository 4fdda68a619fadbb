#include "envs/leg_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot {
namespace {

using Eigen::Vector3d;

// A hand-made leg along x from 0 to 4 m at dt = 0.04 s: the metrics must follow their
// definitions in docs/metrics.md exactly.
class LegMetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    tracker_.Configure(/*settle_steps=*/50, /*tolerance=*/0.1, /*agent_dt=*/0.04);
    tracker_.Begin(0, Vector3d::Zero(), Vector3d(4, 0, 0));
  }
  LegTracker tracker_;
};

TEST_F(LegMetricsTest, StraightApproachSettlesWithEquationNineSpeed) {
  // 100 steps to the target at constant speed, then hold: the final entry is at step 100.
  int settled_at = -1;
  for (int k = 1; k <= 200 && settled_at < 0; ++k) {
    const double x = std::min(4.0, 4.0 * k / 100.0);
    if (tracker_.Update(Vector3d(x, 0, 0), 5.0, 1.0)) settled_at = k;
  }
  // Inside tolerance from x >= 3.9, i.e. step 98; the 50th step inside is step 147.
  EXPECT_EQ(settled_at, 147);
  const LegMetrics m = tracker_.MetricsSoFar(false);
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.settling_time_s, (147 - 50) * 0.04, 1e-12);  // Eq. 9: 0.04 * (Timestep - 50)
  EXPECT_NEAR(m.effective_speed_mps, 4.0 / ((147 - 50) * 0.04), 1e-12);
  EXPECT_DOUBLE_EQ(m.overshoot_m, 0.0);
  EXPECT_FALSE(m.passed_target);
  EXPECT_NEAR(m.energy_j, 147.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.max_tilt_deg, 5.0);
  // Mean distance over the last 50 steps (98..147): 0.08 and 0.04 m, then at the target.
  EXPECT_NEAR(m.nav_error_m, (0.08 + 0.04) / 50, 1e-12);
  EXPECT_NEAR(m.duration_s, 147 * 0.04, 1e-12);
}

TEST_F(LegMetricsTest, OvershootIsMeasuredAlongTheStartTargetLine) {
  // Past the target by 0.3 m along x and 1 m sideways: the overshoot counts only the 0.3 m.
  tracker_.Update(Vector3d(2, 0, 0), 0, 0);
  tracker_.Update(Vector3d(4.3, 1.0, 0), 0, 0);
  tracker_.Update(Vector3d(4.1, 0, 0), 0, 0);
  const LegMetrics m = tracker_.MetricsSoFar(false);
  EXPECT_TRUE(m.passed_target);
  EXPECT_NEAR(m.overshoot_m, 0.3, 1e-12);
}

TEST_F(LegMetricsTest, LeavingTheToleranceRestartsTheCount) {
  for (int k = 0; k < 49; ++k) EXPECT_FALSE(tracker_.Update(Vector3d(4, 0, 0), 0, 0));
  EXPECT_FALSE(tracker_.Update(Vector3d(3.5, 0, 0), 0, 0));  // out at the 50th step
  for (int k = 0; k < 49; ++k) EXPECT_FALSE(tracker_.Update(Vector3d(4, 0, 0), 0, 0));
  EXPECT_TRUE(tracker_.Update(Vector3d(4, 0, 0), 0, 0));
  // Final entry at step 51: settling time 50 steps of 0.04 s.
  EXPECT_NEAR(tracker_.MetricsSoFar(false).settling_time_s, 50 * 0.04, 1e-12);
}

TEST_F(LegMetricsTest, UnsettledLegHasInfiniteSettlingAndZeroSpeed) {
  // Oscillating 1.36 m from the target, as the paper's PID: never settles.
  for (int k = 0; k < 300; ++k) tracker_.Update(Vector3d(4 - 1.36, 0, 0), 0, 0);
  const LegMetrics m = tracker_.MetricsSoFar(true);
  EXPECT_FALSE(m.settled);
  EXPECT_TRUE(std::isinf(m.settling_time_s));
  EXPECT_DOUBLE_EQ(m.effective_speed_mps, 0.0);
  EXPECT_NEAR(m.nav_error_m, 1.36, 1e-9);
  EXPECT_NEAR(m.final_error_m, 1.36, 1e-12);
  EXPECT_TRUE(m.crashed);
}

// A diverged leg has no distance to report: its errors are NaN, never 0 (which reads as a perfect
// flight), and the diverging step still counts as a step of the leg.
TEST_F(LegMetricsTest, DivergedLegHasNaNErrorsNotZero) {
  tracker_.Update(Vector3d(1, 0, 0), 2.0, 0.5);
  tracker_.Diverge();
  const LegMetrics m = tracker_.MetricsSoFar(false);
  EXPECT_TRUE(m.diverged);
  EXPECT_FALSE(m.settled);
  EXPECT_TRUE(std::isnan(m.nav_error_m));
  EXPECT_TRUE(std::isnan(m.final_error_m));
  EXPECT_NEAR(m.duration_s, 2 * 0.04, 1e-12);
  EXPECT_NEAR(m.energy_j, 0.5, 1e-12);  // the diverging step adds no energy
  // Even on its very first step (the mass-1e-9 model diverges there).
  tracker_.Begin(1, Vector3d::Zero(), Vector3d(4, 0, 0));
  tracker_.Diverge();
  EXPECT_TRUE(std::isnan(tracker_.MetricsSoFar(false).nav_error_m));
  EXPECT_EQ(tracker_.steps(), 1);
}

TEST_F(LegMetricsTest, InvalidActionsAreCountedPerLegAndResetByTheNextLeg) {
  tracker_.CountInvalidAction();
  tracker_.Update(Vector3d(1, 0, 0), 0, 0);
  tracker_.CountInvalidAction();
  tracker_.Update(Vector3d(2, 0, 0), 0, 0);
  const LegMetrics m = tracker_.MetricsSoFar(false);
  EXPECT_EQ(m.invalid_actions, 2);
  EXPECT_FALSE(m.diverged);
  EXPECT_NEAR(m.final_error_m, 2.0, 1e-12);  // the flight went on: finite errors
  tracker_.Begin(1, Vector3d(2, 0, 0), Vector3d(4, 0, 0));
  EXPECT_EQ(tracker_.MetricsSoFar(false).invalid_actions, 0);
}

}  // namespace
}  // namespace airpilot
