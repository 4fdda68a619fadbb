#include "envs/drone_vec_env.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "tests/envs/mujoco_test_support.h"
#include "tests/support/allocation_counter.h"

namespace airpilot {
namespace {

using testing::MujocoTest;
using testing::SharedScene;
using testing::TestConfig;

class VecEnvTest : public MujocoTest {};

struct Trace {
  std::vector<float> obs, final_obs, rewards;
  std::vector<uint8_t> flags;
};

Trace RunVec(int threads, int steps, EnvConfig c, int* group_size = nullptr) {
  c.vec_env.num_envs = 5;
  c.vec_env.threads = threads;
  c.vec_env.seed = 42;
  DroneVecEnv vec(SharedScene(), c);
  if (group_size) *group_size = vec.group_size();
  vec.Reset();
  Rng rng(9);
  BatchMatrix actions(vec.num_envs(), vec.action_size());
  Trace t;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < actions.size(); ++i) {
      actions.data()[i] = static_cast<float>(rng.Uniform(-1.2, 1.2));
    }
    vec.Step(actions);
    t.obs.insert(t.obs.end(), vec.observations().data(),
                 vec.observations().data() + vec.observations().size());
    t.final_obs.insert(t.final_obs.end(), vec.final_observations().data(),
                       vec.final_observations().data() + vec.final_observations().size());
    t.rewards.insert(t.rewards.end(), vec.rewards().data(),
                     vec.rewards().data() + vec.rewards().size());
    t.flags.insert(t.flags.end(), vec.terminated().begin(), vec.terminated().end());
    t.flags.insert(t.flags.end(), vec.truncated().begin(), vec.truncated().end());
  }
  return t;
}

TEST_F(VecEnvTest, OneAndTwoThreadsGiveBitwiseEqualResults) {
  EnvConfig c = TestConfig();
  c.task.episode_steps = 60;  // several auto-resets inside the run
  c.disturbances.gusts = "dryden";
  c.disturbances.wind_mode = "random";
  c.disturbances.noise_level = "vicon";
  c.disturbances.randomize_mass = 0.1;
  const Trace one = RunVec(1, 150, c);
  const Trace two = RunVec(2, 150, c);
  EXPECT_EQ(one.obs, two.obs);
  EXPECT_EQ(one.final_obs, two.final_obs);
  EXPECT_EQ(one.rewards, two.rewards);
  EXPECT_EQ(one.flags, two.flags);
}

TEST_F(VecEnvTest, EnvsSteppedTogetherGiveWhatEachGivesAlone) {
  // One thread steps the 5 envs as one group; five threads give each env its own work item, each
  // stepped by itself: the same numbers, auto-resets and disturbances included.
  EnvConfig c = TestConfig();
  c.task.episode_steps = 40;
  c.disturbances.gusts = "dryden";
  c.disturbances.wind_mode = "random";
  c.disturbances.noise_level = "onboard";
  int grouped = 0, single = 0;
  const Trace together = RunVec(1, 120, c, &grouped);
  const Trace alone = RunVec(5, 120, c, &single);
  ASSERT_GE(DroneEnv::kStepsTogether, 5);
  EXPECT_EQ(grouped, 5);
  EXPECT_EQ(single, 1);
  EXPECT_EQ(together.obs, alone.obs);
  EXPECT_EQ(together.final_obs, alone.final_obs);
  EXPECT_EQ(together.rewards, alone.rewards);
  EXPECT_EQ(together.flags, alone.flags);
}

TEST_F(VecEnvTest, EnvIIsSeededSeedPlusI) {
  EnvConfig c = TestConfig();
  c.task.random_targets = true;
  c.task.tolerance = 10.0;  // settles at once, so the next target is drawn from the env's seed
  c.task.settle_steps = 1;
  c.vec_env.num_envs = 3;
  c.vec_env.seed = 7;
  DroneVecEnv vec(SharedScene(), c);
  vec.Reset();
  BatchMatrix actions = BatchMatrix::Zero(3, 3);
  vec.Step(actions);
  for (int i = 0; i < 3; ++i) {
    DroneEnv single(SharedScene(), c, 7 + i);
    std::vector<float> obs(3);
    single.Reset(obs.data());
    const float a[3] = {0, 0, 0};
    single.Step(a, obs.data());
    EXPECT_EQ(single.target(), vec.env(i).target()) << i;
  }
  EXPECT_NE(vec.env(0).target(), vec.env(1).target());
}

TEST_F(VecEnvTest, AutoResetKeepsTheFinalObservationAndSeparatesTruncation) {
  EnvConfig c = TestConfig();
  c.task.episode_steps = 10;
  c.vec_env.num_envs = 2;
  DroneVecEnv vec(SharedScene(), c);
  vec.Reset();
  const BatchMatrix first_obs = vec.observations();
  BatchMatrix actions = BatchMatrix::Zero(2, 3);
  for (int k = 0; k < 9; ++k) {
    vec.Step(actions);
    EXPECT_FALSE(vec.truncated()[0] || vec.terminated()[0]);
  }
  const BatchMatrix before = vec.observations();
  vec.Step(actions);
  EXPECT_TRUE(vec.truncated()[0]);
  EXPECT_FALSE(vec.terminated()[0]);
  EXPECT_EQ(vec.infos()[0].episode_length, 10);
  // The final observation is the one after the 10th step: close to the 9th, not the reset one.
  EXPECT_NE(vec.final_observations().row(0), vec.observations().row(0));
  EXPECT_LT(std::abs(vec.final_observations()(0, 0) - before(0, 0)), 0.2f);
  // The new episode starts where every episode starts.
  EXPECT_EQ(vec.observations().row(0), first_obs.row(0));
  vec.Step(actions);
  EXPECT_FALSE(vec.truncated()[0]);
  EXPECT_EQ(vec.infos()[0].episode_length, 1);
}

TEST_F(VecEnvTest, OneDivergedEnvDoesNotStopTheOthers) {
  EnvConfig c = TestConfig();
  c.vec_env.num_envs = 3;
  c.vec_env.threads = 2;
  DroneVecEnv vec(SharedScene(), c);
  vec.Reset();
  vec.env(1).mutable_data()->qpos[0] = std::numeric_limits<double>::infinity();
  BatchMatrix actions = BatchMatrix::Zero(3, 3);
  vec.Step(actions);
  EXPECT_TRUE(vec.truncated()[1]);
  EXPECT_TRUE(vec.infos()[1].flags & kDiverged);
  EXPECT_FALSE(vec.truncated()[0] || vec.truncated()[2]);
  EXPECT_EQ(vec.infos()[0].flags & kDiverged, 0u);
  for (int k = 0; k < 5; ++k) vec.Step(actions);
  EXPECT_EQ(vec.infos()[1].episode_length, 5) << "reset and flying again";
}

TEST_F(VecEnvTest, SteppingAllocatesNothingAfterReset) {
  EnvConfig c = TestConfig();
  c.task.episode_steps = 40;  // auto-resets inside the counted window too
  c.task.settle_steps = 2;
  c.task.tolerance = 10.0;  // legs settle and new targets are drawn
  c.disturbances.gusts = "dryden";
  c.disturbances.noise_level = "onboard";
  c.disturbances.latency_s = 0.02;
  c.vec_env.num_envs = 4;
  c.vec_env.threads = 2;
  DroneVecEnv vec(SharedScene(), c);
  vec.Reset();
  BatchMatrix actions = BatchMatrix::Constant(4, 3, 0.3f);
  vec.Step(actions);
  {
    testing::AllocationCounter allocations;
    for (int k = 0; k < 200; ++k) vec.Step(actions);
    EXPECT_EQ(allocations.count(), 0);
  }
  // The counter does see allocations on the threads that step (else the test would be vacuous).
  core::ThreadPool pool(2);
  // The pointers escape through an atomic, so the compiler may not elide the new/delete pair.
  static std::atomic<int*> sink[2];
  const std::function<void(int)> allocate = [](int i) { sink[i] = new int(i); };
  testing::AllocationCounter allocations;
  pool.ParallelFor(2, allocate);
  EXPECT_EQ(allocations.count(), 2);
  delete sink[0].load();
  delete sink[1].load();
}

}  // namespace
}  // namespace airpilot
