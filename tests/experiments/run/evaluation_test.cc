// The evaluation's summary of hand-made legs: how diverged legs and invalid actions enter the
// means and rates (docs/metrics.md), so that a diverging controller never looks precise.
#include "experiments/run/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace airpilot
