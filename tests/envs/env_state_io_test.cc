#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "envs/drone_vec_env.h"
#include "tests/envs/mujoco_test_support.h"
#include "tests/support/field_list_check.h"

namespace airpilot {
namespace {

using testing::ExpectFieldListCoversItsType;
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

std::vector<float> Fly(DroneVecEnv& vec, Rng& rng, int steps) {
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
  DroneVecEnv a(SharedScene(), c);
  a.Reset();
  Rng actions(1);
  Fly(a, actions, 45);
  std::stringstream state;
  a.WriteState(state);
  c.vec_env.seed = 99;
  DroneVecEnv b(SharedScene(), c);
  b.Reset();
  b.ReadState(state);
  EXPECT_EQ(a.observations(), b.observations());
  Rng actions_b = actions;
  EXPECT_EQ(Fly(a, actions, 100), Fly(b, actions_b, 100));
}

// What the next steps read and what they add up, as doubles: mjData's step state, the leg's sums
// and the episode's (observations and rewards, floats, hid a last-bit difference in qpos that
// the training legs then showed: issue 29).
std::vector<double> DoublesOf(const DroneVecEnv& vec) {
  std::vector<double> out;
  for (int i = 0; i < vec.num_envs(); ++i) {
    std::vector<mjtNum> mj;
    vec.env(i).drone().SaveData(mj);
    out.insert(out.end(), mj.begin(), mj.end());
    const AirPilotTaskState& t = vec.env(i).task_state();
    const LegMetrics leg = t.leg.MetricsSoFar(false);
    for (double v : {leg.energy_j, leg.nav_error_m, leg.final_error_m, leg.overshoot_m,
                     leg.max_tilt_deg, t.total_energy_j, t.episode.episode_return, t.pe_integral,
                     t.error_integral.x(), t.error_integral.y(), t.error_integral.z()}) {
      out.push_back(v);
    }
    const DroneState& d = vec.env(i).drone_state();
    for (int k = 0; k < 3; ++k) out.push_back(d.measurement.position[k]);
    for (int k = 0; k < 3; ++k) out.push_back(d.wind_velocity[k]);
  }
  return out;
}

// A VecEnv read back from a checkpoint, stepped, equals the VecEnv that was never saved, stepped:
// saved at several moments of long episodes of 8 envs, as PPO saves between rollouts.
TEST_F(EnvStateIoTest, ReadStateThenStepEqualsStepWithoutTheSave) {
  EnvConfig c = Disturbed();
  c.vec_env.num_envs = 8;
  c.task.episode_steps = 90;
  DroneVecEnv a(SharedScene(), c);
  a.Reset();
  Rng actions(4);
  BatchMatrix act(a.num_envs(), a.action_size());
  std::vector<std::unique_ptr<DroneVecEnv>> restored;  // one per save, stepping beside `a`
  for (int k = 0; k < 240; ++k) {
    if (k % 40 == 7) {
      std::stringstream saved;
      a.WriteState(saved);
      c.vec_env.seed = 1000 + k;
      restored.push_back(std::make_unique<DroneVecEnv>(SharedScene(), c));
      restored.back()->ReadState(saved);  // into a fresh VecEnv, as a resumed training does
      ASSERT_EQ(DoublesOf(*restored.back()), DoublesOf(a)) << "step " << k;
    }
    for (int i = 0; i < act.size(); ++i) act.data()[i] = static_cast<float>(actions.Uniform(-1, 1));
    a.Step(act);
    const std::vector<double> expected = DoublesOf(a);
    for (size_t r = 0; r < restored.size(); ++r) {
      restored[r]->Step(act);
      ASSERT_EQ(DoublesOf(*restored[r]), expected)
          << "saved at step " << 40 * r + 7 << ", now step " << k;
      ASSERT_EQ(restored[r]->observations(), a.observations());
    }
  }
}

// Two VecEnvs built alike and flown alike write the same bytes, and a state read back writes
// exactly the bytes it was read from (every member is written and read back, none skipped).
TEST_F(EnvStateIoTest, EqualStatesWriteEqualBytesAndReadBackWritesThemAgain) {
  const EnvConfig c = Disturbed();
  std::string bytes[2];
  for (std::string& b : bytes) {
    auto vec = std::make_unique<DroneVecEnv>(SharedScene(), c);  // on the heap, as training's
    vec->Reset();
    Rng actions(3);
    Fly(*vec, actions, 60);
    std::stringstream state;
    vec->WriteState(state);
    b = state.str();
  }
  ASSERT_FALSE(bytes[0].empty());
  EXPECT_TRUE(bytes[0] == bytes[1]) << "two equal states wrote different bytes";
  EnvConfig other = c;
  other.vec_env.seed = 77;
  DroneVecEnv b(SharedScene(), other);
  b.Reset();
  std::stringstream in(bytes[0]);
  b.ReadState(in);
  std::stringstream again;
  b.WriteState(again);
  EXPECT_TRUE(again.str() == bytes[0]) << "a state read back writes other bytes";
}

// Every member of the drone's and the task's state is in its type's field list
// (tests/support/field_list_check.h), down to the control laws and the sensor samples.
TEST_F(EnvStateIoTest, EveryStateMemberIsInItsTypesFieldList) {
  DroneVecEnv vec(SharedScene(), Disturbed());
  vec.Reset();
  const DroneEnv& env = vec.env(0);
  ExpectFieldListCoversItsType(env.drone_state(), "DroneState");
  ExpectFieldListCoversItsType(env.task_state(), "AirPilotTaskState");
  ExpectFieldListCoversItsType(env.info(), "StepInfo");
}

TEST_F(EnvStateIoTest, TruncatedOrForeignStateIsRefused) {
  EnvConfig c = Disturbed();
  DroneVecEnv a(SharedScene(), c);
  a.Reset();
  std::stringstream state;
  a.WriteState(state);
  const std::string bytes = state.str();
  std::stringstream truncated(bytes.substr(0, bytes.size() / 2));
  DroneVecEnv b(SharedScene(), c);
  EXPECT_THROW(b.ReadState(truncated), std::runtime_error);
  c.vec_env.num_envs = 2;
  DroneVecEnv other(SharedScene(), c);
  std::stringstream again(bytes);
  EXPECT_THROW(other.ReadState(again), std::runtime_error);
}

}  // namespace
}  // namespace airpilot
