// The track task inside the generic drone env and its VecEnv: episodes of laps x period, the
// episode's metrics in the final step's info, replay from a snapshot and from a checkpoint
// stream, and no allocation while stepping.
#include "envs/track/track_env.h"

#include <gtest/gtest.h>

#include <sstream>

#include "tests/envs/mujoco_test_support.h"
#include "tests/support/allocation_counter.h"

namespace airpilot {
namespace {

using testing::MujocoTest;
using testing::SharedScene;
using testing::TestConfig;

TrackParams ShortCircle() {
  TrackParams t;
  t.shape = "circle";
  t.size = 1.0;
  t.period = 4.0;
  t.laps = 1.5;  // 150 agent steps
  return t;
}

class TrackEnvTest : public MujocoTest {};

TEST_F(TrackEnvTest, TheSpecAndEpisodeFollowTheLaps) {
  const EnvConfig c = TestConfig();
  TrackEnv env(SharedScene(), c, TrackParamsOf(c, ShortCircle()), 7);
  EXPECT_EQ(env.spec().max_episode_steps, 150);
  EXPECT_EQ(env.spec().observation_size, 3);
  EXPECT_EQ(env.spec().action_low[0], -1.0f);  // gains mode, clip: as the goto task's
  std::vector<float> obs(3);
  env.Reset(obs.data());
  const float action[3] = {0.0f, -1.0f, -1.0f};
  int steps = 0;
  StepResult r;
  do {
    r = env.Step(action, obs.data());
    ++steps;
  } while (!r.terminated && !r.truncated);
  EXPECT_EQ(steps, 150);
  EXPECT_TRUE(r.truncated);
  EXPECT_TRUE(env.info().flags & kLegDone);
  EXPECT_EQ(env.info().metrics.laps, 1);
  EXPECT_EQ(env.info().episode_length, 150);
  EXPECT_TRUE(std::isfinite(env.info().metrics.rms_error_after_first_lap_m));
}

// Flies `n` steps of a gain schedule that varies with the step, recording the observations.
std::vector<float> Fly(TrackEnv& env, int n) {
  std::vector<float> trace, obs(env.observation_size());
  for (int k = 0; k < n; ++k) {
    const float action[3] = {0.5f * std::sin(0.1f * k), -0.5f, 0.2f};
    const StepResult r = env.Step(action, obs.data());
    trace.insert(trace.end(), obs.begin(), obs.end());
    trace.push_back(static_cast<float>(r.reward));
  }
  return trace;
}

TEST_F(TrackEnvTest, ASnapshotAndACheckpointStreamReplayExactly) {
  EnvConfig c = TestConfig();
  c.disturbances.wind_mode = "random";  // a seeded disturbance: replay must restore its stream
  TrackEnv env(SharedScene(), c, TrackParamsOf(c, ShortCircle()), 3);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  Fly(env, 40);
  TrackEnv::Snapshot snapshot;
  env.Save(snapshot);
  std::stringstream stream;
  env.WriteState(stream);
  const std::vector<float> first = Fly(env, 60);
  env.Restore(snapshot);
  EXPECT_EQ(Fly(env, 60), first);
  // Into a fresh env of the same config, through the binary stream.
  TrackEnv other(SharedScene(), c, TrackParamsOf(c, ShortCircle()), 99);
  other.ReadState(stream);
  EXPECT_EQ(Fly(other, 60), first);
  EXPECT_EQ(other.task_state().step, 100);
}

TEST_F(TrackEnvTest, AVecEnvAutoResetsAtTheEndOfTheLapsWithoutAllocating) {
  EnvConfig c = TestConfig();
  c.vec_env.num_envs = 3;
  TrackVecEnv vec(SharedScene(), c, ShortCircle());
  vec.Reset();
  core::BatchMatrix actions(3, 3);
  actions.setZero();
  actions.col(1).setConstant(-1.0f);
  int done = 0;
  vec.Step(actions);  // warm-up: first-touch buffers
  testing::AllocationCounter counter;
  for (int k = 1; k < 150; ++k) {
    vec.Step(actions);
    for (int i = 0; i < 3; ++i) done += vec.truncated()[i];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(done, 3);  // each env's episode ended once, on its 150th step
  for (int i = 0; i < 3; ++i) EXPECT_EQ(vec.env(i).task_state().step, 0);  // reset again
}

}  // namespace
}  // namespace airpilot
