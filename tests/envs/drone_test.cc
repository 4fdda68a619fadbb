// The drone without a task: hover, velocity tracking, divergence and replay.
#include "envs/drone.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

using Eigen::Vector3d;
using testing::MujocoTest;
using testing::SharedScene;
using testing::TestConfig;

class DroneTest : public MujocoTest {
 protected:
  static std::unique_ptr<Drone> MakeDrone(const EnvConfig& c = TestConfig()) {
    return std::make_unique<Drone>(SharedScene(), c.model, c.cascade, c.disturbances,
                                   c.task.agent_rate_hz);
  }
  Rng rng_;
};

TEST_F(DroneTest, ResetHoversAtThePoseWithThePhysicsStepsOfOneAgentStep) {
  auto drone = MakeDrone();
  drone->Seed(1);
  drone->Reset(Vector3d(1, 2, 1.5), rng_);
  EXPECT_EQ(drone->position(), Vector3d(1, 2, 1.5));
  EXPECT_EQ(drone->velocity(), Vector3d::Zero());
  EXPECT_EQ(drone->measurement().position, Vector3d(1, 2, 1.5));
  EXPECT_EQ(drone->state().position_setpoint, Vector3d(1, 2, 1.5));
  EXPECT_NEAR(drone->tilt_deg(), 0.0, 1e-9);
  EXPECT_EQ(drone->physics_steps_per_step(), 20);  // 500 Hz physics, 25 Hz agent
}

TEST_F(DroneTest, HoverHoldsPosition) {
  auto drone = MakeDrone();
  drone->Seed(1);
  const Vector3d start(0, 0, 1);
  drone->Reset(start, rng_);
  drone->SetPositionSetpoint(start, 0.0);
  double worst = 0.0;
  for (int k = 0; k < 250; ++k) {  // 10 s
    const DroneStepResult r = drone->Step();
    ASSERT_FALSE(r.diverged);
    EXPECT_EQ(r.contact_geom, -1);
    EXPECT_GT(r.energy_j, 0.0);
    worst = std::max(worst, (drone->position() - start).norm());
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_NEAR(drone->time(), 10.0, 1e-9);
}

TEST_F(DroneTest, VelocitySetpointIsTracked) {
  auto drone = MakeDrone();
  drone->Seed(1);
  drone->Reset(Vector3d(0, 0, 1), rng_);
  drone->SetVelocitySetpoint(Vector3d(0.5, 0, 0), 0.0);
  EXPECT_EQ(drone->state().velocity_setpoint, Vector3d(0.5, 0, 0));
  for (int k = 0; k < 100; ++k) ASSERT_FALSE(drone->Step().diverged);  // 4 s
  EXPECT_NEAR(drone->velocity().x(), 0.5, 0.05);
  EXPECT_NEAR(drone->velocity().y(), 0.0, 0.05);
  EXPECT_NEAR(drone->position().z(), 1.0, 0.05);
}

TEST_F(DroneTest, DivergingStateIsDetectedAndStaysUntilReset) {
  auto drone = MakeDrone();
  drone->Seed(1);
  drone->Reset(Vector3d(0, 0, 1), rng_);
  drone->mutable_data()->qvel[0] = std::numeric_limits<double>::quiet_NaN();
  DroneStepResult r = drone->Step();
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.energy_j, 0.0);  // no physics step was taken
  EXPECT_TRUE(drone->Step().diverged);
  drone->Reset(Vector3d(0, 0, 1), rng_);
  EXPECT_FALSE(drone->Step().diverged);
  // A speed beyond any flight is divergence too, before MuJoCo's own check.
  drone->mutable_data()->qvel[2] = 1e4;
  EXPECT_TRUE(drone->Step().diverged);
}

TEST_F(DroneTest, FallingWithoutThrustTouchesTheFloor) {
  auto drone = MakeDrone();
  drone->Seed(1);
  drone->Reset(Vector3d(0, 0, 0.3), rng_);
  drone->SetVelocitySetpoint(Vector3d(0, 0, -5.0), 0.0);
  bool touched = false;
  for (int k = 0; k < 100 && !touched; ++k) touched = drone->Step().contact_geom >= 0;
  EXPECT_TRUE(touched);
}

TEST_F(DroneTest, SaveAndRestoreReplayBitForBit) {
  EnvConfig c = TestConfig();
  c.disturbances.wind_mode = "random";
  c.disturbances.noise_level = "onboard";
  c.disturbances.motor_noise_std = 0.02;
  auto drone = MakeDrone(c);
  drone->Seed(7);
  drone->Reset(Vector3d(0, 0, 1), rng_);
  drone->SetVelocitySetpoint(Vector3d(0.3, -0.2, 0.1), 0.2);
  for (int k = 0; k < 10; ++k) drone->Step();
  const DroneState saved = drone->state();
  std::vector<mjtNum> mj;
  drone->SaveData(mj);
  std::vector<Vector3d> first;
  for (int k = 0; k < 20; ++k) {
    drone->Step();
    first.push_back(drone->position());
  }
  drone->Restore(saved, mj);
  for (int k = 0; k < 20; ++k) {
    drone->Step();
    EXPECT_EQ(drone->position(), first[k]) << "step " << k;
  }
}

}  // namespace
}  // namespace airpilot
