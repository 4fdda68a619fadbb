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

// Restore puts back exactly what SaveData took, whatever the moment (in flight, on the floor):
// it once ran mj_forward last, which normalises the quaternion in qpos again (a last-bit change)
// and recomputes qacc_warmstart, so that a drone restored from a checkpoint flew on 1e-16 away
// from the one that was never saved (issue 29). Then both drones, the restored one a fresh drone
// of another seed, fly on to the bit.
TEST_F(DroneTest, RestoreThenStepEqualsStepWithoutTheSave) {
  EnvConfig c = TestConfig();
  c.disturbances.wind_mode = "random";
  c.disturbances.gusts = "dryden";
  c.disturbances.noise_level = "onboard";
  c.disturbances.motor_noise_std = 0.02;
  auto flown = MakeDrone(c);
  flown->Seed(3);
  flown->Reset(Vector3d(0, 0, 0.6), rng_);
  Rng setpoints(9);
  std::vector<std::unique_ptr<Drone>> restored;  // one per save, each flying on beside `flown`
  bool touched = false;
  for (int k = 0; k < 120; ++k) {
    // Wander, then come down onto the floor and stay there: contacts in the last saves.
    const Vector3d v = k < 80 ? Vector3d(setpoints.Uniform(-1, 1), setpoints.Uniform(-1, 1),
                                         setpoints.Uniform(-0.5, 0.5))
                              : Vector3d(0, 0, -2);
    const double yaw = setpoints.Uniform(-1, 1);
    std::vector<mjtNum> expected;
    flown->SetVelocitySetpoint(v, yaw);
    touched = flown->Step().contact_geom >= 0 || touched;
    flown->SaveData(expected);
    for (size_t r = 0; r < restored.size(); ++r) {
      restored[r]->SetVelocitySetpoint(v, yaw);
      restored[r]->Step();
      std::vector<mjtNum> got;
      restored[r]->SaveData(got);
      ASSERT_EQ(got, expected) << "saved at step " << 10 * r << ", now step " << k;
    }
    if (k % 10 != 0) continue;
    // Saved now, restored into a fresh drone of another seed and pose.
    std::vector<mjtNum> mj, again;
    flown->SaveData(mj);
    restored.push_back(MakeDrone(c));
    restored.back()->Seed(1000 + k);
    Rng other(k);
    restored.back()->Reset(Vector3d(1, 1, 1), other);
    restored.back()->Restore(flown->state(), mj);
    restored.back()->SaveData(again);
    ASSERT_EQ(again, mj) << "step " << k;  // time, qpos, qvel, act, qacc_warmstart, ctrl
  }
  EXPECT_TRUE(touched);
}

TEST_F(DroneTest, StepTogetherComputesWhatEachStepWould) {
  // Four drones as different as a batch gets: wind, gusts and sensor noise in one, another agent
  // rate (10 physics steps, not 20) in another, and one that diverges half-way. Stepped together
  // they must fly as they fly alone, to the bit, and the others must not notice the diverged one.
  EnvConfig windy = TestConfig();
  windy.disturbances.wind_mode = "random";
  windy.disturbances.gusts = "dryden";
  windy.disturbances.noise_level = "onboard";
  EnvConfig fast = TestConfig();
  fast.task.agent_rate_hz = 50.0;
  const std::vector<EnvConfig> configs = {TestConfig(), windy, fast, TestConfig()};
  std::vector<std::unique_ptr<Drone>> alone, together;
  for (int i = 0; i < 4; ++i) {
    for (auto* set : {&alone, &together}) {
      set->push_back(MakeDrone(configs[i]));
      Drone& d = *set->back();
      d.Seed(11 + i);
      Rng rng(5 + i);
      d.Reset(Vector3d(0.5 * i, -0.3 * i, 1.0 + 0.2 * i), rng);
      d.SetVelocitySetpoint(Vector3d(0.4 - 0.3 * i, 0.2 * i, 0.1), 0.3 * i);
    }
  }
  ASSERT_EQ(alone[2]->physics_steps_per_step(), 10);
  Drone* group[4] = {together[0].get(), together[1].get(), together[2].get(), together[3].get()};
  for (int k = 0; k < 40; ++k) {
    if (k == 20) {
      alone[3]->mutable_data()->qvel[1] = std::numeric_limits<double>::quiet_NaN();
      together[3]->mutable_data()->qvel[1] = std::numeric_limits<double>::quiet_NaN();
    }
    DroneStepResult results[4];
    Drone::StepTogether(group, results, 4);
    for (int i = 0; i < 4; ++i) {
      const DroneStepResult r = alone[i]->Step();
      EXPECT_EQ(r.energy_j, results[i].energy_j) << "drone " << i << ", step " << k;
      EXPECT_EQ(r.max_tilt_deg, results[i].max_tilt_deg) << "drone " << i << ", step " << k;
      EXPECT_EQ(r.contact_geom, results[i].contact_geom) << "drone " << i << ", step " << k;
      EXPECT_EQ(r.diverged, results[i].diverged) << "drone " << i << ", step " << k;
      if (i != 3) {
        ASSERT_EQ(alone[i]->position(), together[i]->position()) << "drone " << i << ", " << k;
        ASSERT_EQ(alone[i]->velocity(), together[i]->velocity()) << "drone " << i << ", " << k;
        EXPECT_EQ(alone[i]->measurement().attitude.coeffs(),
                  together[i]->measurement().attitude.coeffs());
        EXPECT_EQ(alone[i]->time(), together[i]->time());
      }
    }
  }
  EXPECT_TRUE(together[3]->state().diverged);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(together[i]->state().diverged);
  // Half the physics steps per agent step: half the simulated time.
  EXPECT_NEAR(together[2]->time(), 0.5 * together[0]->time(), 1e-9);
  EXPECT_GT((together[0]->position() - Vector3d(0, 0, 1)).norm(), 0.2);  // it flew

  EXPECT_THROW(Drone::StepTogether(group, nullptr, 0), std::logic_error);
  Drone* too_many[Drone::kMaxTogether + 1] = {};
  DroneStepResult results[Drone::kMaxTogether + 1];
  EXPECT_THROW(Drone::StepTogether(too_many, results, Drone::kMaxTogether + 1), std::logic_error);
}

}  // namespace
}  // namespace airpilot
