#include "agents/baselines/paper_pid_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"

namespace airpilot::agents {
namespace {

ControllerInput At(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                   const Eigen::Vector3d& target) {
  ControllerInput in;
  in.position = position;
  in.velocity = velocity;
  in.target = target;
  in.dt = 0.5;
  return in;
}

// Eq. 5 term by term, with no Eq. 7: the setpoint is Kp e - Kd v + Ki int e, in m/s.
TEST(PaperPidControllerTest, SendsTheUnnormalisedEq5Velocity) {
  PaperPidController c({2.0, 0.5, 0.25}, 0.0);
  EXPECT_EQ(c.action_mode(), "velocity_mps");
  float a[3];
  c.Act(At({0, 0, 1}, {1.0, 0, 0}, {4, 0, 1}), a);
  // e = (4, 0, 0); int e = 4 * 0.5 = 2 after this step; de/dt = -v.
  EXPECT_FLOAT_EQ(a[0], 2.0f * 4.0f + 0.5f * 2.0f - 0.25f * 1.0f);
  EXPECT_FLOAT_EQ(a[1], 0.0f);
  EXPECT_GT(a[0], 1.0f);  // no Eq. 7: far beyond 1 m/s
}

TEST(PaperPidControllerTest, IntegralWindsUpUnlessLimitedAndRestartsOnANewTarget) {
  PaperPidController unlimited({0.0, 1.0, 0.0}, 0.0);
  PaperPidController limited({0.0, 1.0, 0.0}, 1.5);
  float a[3], b[3];
  for (int k = 1; k <= 10; ++k) {
    unlimited.Act(At({0, 0, 1}, {0, 0, 0}, {1, 0, 1}), a);
    limited.Act(At({0, 0, 1}, {0, 0, 0}, {1, 0, 1}), b);
    EXPECT_FLOAT_EQ(a[0], 0.5f * k);
    EXPECT_FLOAT_EQ(b[0], std::min(0.5f * k, 1.5f));
  }
  // A new target: the integral starts again from this step's error.
  unlimited.Act(At({0, 0, 1}, {0, 0, 0}, {0, 2, 1}), a);
  EXPECT_FLOAT_EQ(a[0], 0.0f);
  EXPECT_FLOAT_EQ(a[1], 1.0f);
}

TEST(PaperPidControllerTest, AMovingTargetKeepsItsIntegral) {
  PaperPidController pid({0.0, 1.0, 0.0}, 0.0);
  float a[3];
  // The reference moves 0.1 m per step along y, the drone stays 1 m behind it along x.
  for (int k = 1; k <= 4; ++k) {
    ControllerInput in = At({0, 0.1 * k, 1}, {0, 0, 0}, {1, 0.1 * k, 1});
    in.moving_target = true;
    pid.Act(in, a);
    EXPECT_FLOAT_EQ(a[0], 0.5f * k) << k;  // winds up as for a fixed target: one leg
  }
}

TEST(PaperPidControllerTest, NegativeOrNonFiniteSettingsAreRejected) {
  EXPECT_THROW(PaperPidController({-1.0, 0.0, 0.0}, 0.0), airpilot::BadInputError);
  EXPECT_THROW(PaperPidController({1.0, NAN, 0.0}, 0.0), airpilot::BadInputError);
  EXPECT_THROW(PaperPidController({1.0, 0.0, 0.0}, -1.0), airpilot::BadInputError);
}

}  // namespace
}  // namespace airpilot::agents
