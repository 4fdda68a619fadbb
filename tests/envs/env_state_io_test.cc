#include <gtest/gtest.h>

#include <sstream>

#include "envs/clover_vec_env.h"
#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

using testing::MujocoTest;
using testing::SharedScene;
using testing::TestConfig;

class EnvStateIoTest : public MujocoTest {};

EnvConfig Disturbed() {
  EnvConfig c = TestConfig();
  c.vec_env.num_envs = 3;
  c.vec_env.threads = 2;
  c.task.episode_steps = 70;
  c.task.settle_steps = 5;
  c.task.tolerance = 0.6;
  c.disturbances.wind_mode = "random";
  c.disturbances.gusts = "dryden";
  c.disturbances.noise_level = "onboard";
  c.disturbances.latency_s = 0.01;
  c.disturbances.motor_noise_std = 0.02;
  c.disturbances.randomize_mass = 0.1;
  return c;
}

std::vector<float> Fly(CloverVecEnv& vec, Rng& rng, int steps) {
  BatchMatrix actions(vec.num_envs(), vec.action_size());
  std::vector<float> trace;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < actions.size(); ++i)
      actions.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
    vec.Step(actions);
    trace.insert(trace.end(), vec.observations().data(),
                 vec.observations().data() + vec.observations().size());
    trace.insert(trace.end(), vec.rewards().data(), vec.rewards().data() + vec.num_envs());
  }
  return trace;
}

// Write the state mid-episode, read it into a VecEnv built with another seed, fly both on: the
// same numbers bit for bit (what --resume relies on).
TEST_F(EnvStateIoTest, ReadStateContinuesBitForBit) {
  EnvConfig c = Disturbed();
  CloverVecEnv a(SharedScene(), c);
  a.Reset();
  Rng actions(1);
  Fly(a, actions, 45);
  std::stringstream state;
  a.WriteState(state);
  c.vec_env.seed = 99;
  CloverVecEnv b(SharedScene(), c);
  b.Reset();
  b.ReadState(state);
  EXPECT_EQ(a.observations(), b.observations());
  Rng actions_b = actions;
  EXPECT_EQ(Fly(a, actions, 100), Fly(b, actions_b, 100));
}

TEST_F(EnvStateIoTest, TruncatedOrForeignStateIsRefused) {
  EnvConfig c = Disturbed();
  CloverVecEnv a(SharedScene(), c);
  a.Reset();
  std::stringstream state;
  a.WriteState(state);
  const std::string bytes = state.str();
  std::stringstream truncated(bytes.substr(0, bytes.size() / 2));
  CloverVecEnv b(SharedScene(), c);
  EXPECT_THROW(b.ReadState(truncated), std::runtime_error);
  c.vec_env.num_envs = 2;
  CloverVecEnv other(SharedScene(), c);
  std::stringstream again(bytes);
  EXPECT_THROW(other.ReadState(again), std::runtime_error);
}

}  // namespace
}  // namespace airpilot
