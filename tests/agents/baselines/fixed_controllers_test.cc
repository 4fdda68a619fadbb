#include "agents/baselines/fixed_controllers.h"

#include <gtest/gtest.h>

#include "common/errors.h"

namespace airpilot::agents {
namespace {

const PidGainBounds kBounds{{0.0, 0.0, 1.0}, {2.0, 0.4, 3.0}};

TEST(FixedControllersTest, FixedPidMapsItsGainsOntoTheActionRange) {
  FixedPidController c({1.0, 0.4, 1.0}, kBounds);
  float a[3];
  c.Act({}, a);
  EXPECT_FLOAT_EQ(a[0], 0.0f);   // mid-range
  EXPECT_FLOAT_EQ(a[1], 1.0f);   // top
  EXPECT_FLOAT_EQ(a[2], -1.0f);  // bottom
  EXPECT_EQ(c.action_mode(), "gains");
}

TEST(FixedControllersTest, GainsOutsideTheEnvRangeAreRejected) {
  EXPECT_THROW(FixedPidController({2.5, 0.0, 1.0}, kBounds), airpilot::BadInputError);
  EXPECT_THROW(FixedPidController({1.0, -0.1, 1.0}, kBounds), airpilot::BadInputError);
}

TEST(FixedControllersTest, Px4DefaultIsGivenTheTarget) {
  Px4DefaultController c;
  ControllerInput in;
  in.target = {5.0, 5.0, 1.5};
  float a[3];
  c.Act(in, a);
  EXPECT_FLOAT_EQ(a[0], 5.0f);
  EXPECT_FLOAT_EQ(a[2], 1.5f);
  EXPECT_EQ(c.action_mode(), "position");
}

}  // namespace
}  // namespace airpilot::agents
