// The [planner] table's own checks: the least safety margin is half a cell's space diagonal,
// sqrt(3)/2 x resolution, tested on both sides of that boundary.
#include "agents/planning/planner_params.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot::planning {
namespace {

std::vector<ParamError> ValidateWithMargin(double resolution, double margin) {
  PlannerParams p;
  p.resolution = resolution;
  p.safety_margin = margin;
  return p.Validate();
}

TEST(PlannerParamsTest, MarginOfHalfTheSpaceDiagonalIsTheLeastAccepted) {
  for (double resolution : {0.05, 0.1, 0.3}) {
    const double least = std::sqrt(3.0) / 2.0 * resolution;
    EXPECT_TRUE(ValidateWithMargin(resolution, least).empty()) << resolution;
    EXPECT_TRUE(ValidateWithMargin(resolution, 2.0 * least).empty()) << resolution;
    // Just under the boundary, and at 0.8 x resolution: above half a face diagonal
    // (sqrt(2)/2 = 0.707), which covers a planar step but not a step through a cell corner.
    for (double margin :
         {std::nextafter(least, 0.0), 0.8 * resolution, std::sqrt(2.0) / 2.0 * resolution}) {
      const std::vector<ParamError> errors = ValidateWithMargin(resolution, margin);
      ASSERT_EQ(errors.size(), 1u) << resolution << " " << margin;
      EXPECT_EQ(errors[0].key, "safety_margin");
      EXPECT_NE(errors[0].message.find("sqrt(3)/2 x resolution"), std::string::npos)
          << errors[0].message;
    }
  }
}

TEST(PlannerParamsTest, DefaultsAreValidAndInflateByRadiusPlusMargin) {
  const PlannerParams p;
  EXPECT_TRUE(p.Validate().empty());
  EXPECT_DOUBLE_EQ(p.inflation(), p.drone_radius + p.safety_margin);
}

}  // namespace
}  // namespace airpilot::planning
