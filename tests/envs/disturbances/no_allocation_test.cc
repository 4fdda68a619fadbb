// Checks the contract that the per-step updates never touch the heap:
// tests/support/allocation_counter counts calls of operator new, and each Update runs between two
// readings of the count.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <vector>

#include "envs/disturbances/motor_noise.h"
#include "envs/disturbances/sensor_model.h"
#include "envs/disturbances/wind_model.h"
#include "tests/support/allocation_counter.h"

namespace airpilot::disturbances {
namespace {

TEST(NoAllocationTest, PerStepUpdatesDoNotAllocate) {
  DisturbanceParams p;
  p.wind_mode = "random";
  p.gusts = "dryden";
  p.noise_level = "onboard";
  p.latency_s = 0.01;
  p.motor_noise_std = 0.05;
  Rng rng(1);
  WindModel wind;
  wind.Reset(p, rng);
  SensorModel sensor;
  sensor.Configure(p, 0.002);
  sensor.Reset(Measurement{});
  MotorNoise motors;
  motors.Configure(p);

  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  testing::AllocationCounter allocations;
  for (int i = 0; i < 1000; ++i) {
    sum += wind.Update(0.002, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero(), rng);
    sum += sensor.Update(Measurement{}, rng).position;
    sum.x() += motors.Apply(Eigen::Vector4d::Ones(), rng).sum();
  }
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_TRUE(sum.allFinite());
  // The counter sees allocations at all (else the test above would pass vacuously).
  auto* probe = new std::vector<double>(8);
  EXPECT_GE(allocations.count(), 2);
  delete probe;
}

}  // namespace
}  // namespace airpilot::disturbances
