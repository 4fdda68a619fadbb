#include "envs/drone_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "common/errors.h"
#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

using Eigen::Vector3d;
using testing::MujocoTest;
using testing::SharedScene;
using testing::TestConfig;

class DroneEnvTest : public MujocoTest {};

TEST_F(DroneEnvTest, PaperObservationAtResetIsTheDistanceToTheFirstTarget) {
  DroneEnv env(SharedScene(), TestConfig(), 3);
  ASSERT_EQ(env.observation_size(), 3);
  std::vector<float> obs(3);
  env.Reset(obs.data());
  EXPECT_FLOAT_EQ(obs[0], static_cast<float>((Vector3d(5, 5, 1.5) - Vector3d(0, 0, 1)).norm()));
  EXPECT_FLOAT_EQ(obs[1], 0.0f);
  EXPECT_FLOAT_EQ(obs[2], 0.0f);
  EXPECT_EQ(env.position(), Vector3d(0, 0, 1));
}

TEST_F(DroneEnvTest, RichObservationHasErrorVelocityIntegralAndBodyAxis) {
  EnvConfig c = TestConfig();
  c.task.observation = "rich";
  DroneEnv env(SharedScene(), c, 3);
  ASSERT_EQ(env.observation_size(), 12);
  std::vector<float> obs(12);
  env.Reset(obs.data());
  EXPECT_FLOAT_EQ(obs[0], 5.0f);
  EXPECT_FLOAT_EQ(obs[1], 5.0f);
  EXPECT_FLOAT_EQ(obs[2], 0.5f);
  EXPECT_FLOAT_EQ(obs[11], 1.0f);  // level: body z is world z
}

TEST_F(DroneEnvTest, NonFiniteAndOutOfRangeActionsAreFlaggedNotFatal) {
  DroneEnv env(SharedScene(), TestConfig(), 3);
  std::vector<float> obs(3);
  env.Reset(obs.data());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float bad[3] = {nan, std::numeric_limits<float>::infinity(), 0.0f};
  StepResult r = env.Step(bad, obs.data());
  EXPECT_TRUE(env.info().flags & kActionInvalid);
  EXPECT_FALSE(r.terminated || r.truncated);
  for (float v : obs) EXPECT_TRUE(std::isfinite(v));
  const float big[3] = {5.0f, -3.0f, 0.0f};
  env.Step(big, obs.data());
  EXPECT_TRUE(env.info().flags & kActionClipped);
  EXPECT_FALSE(env.info().flags & kActionInvalid);
  EXPECT_DOUBLE_EQ(env.task_state().gains.kp, TestConfig().task.kp_max);
  EXPECT_DOUBLE_EQ(env.task_state().gains.ki, TestConfig().task.ki_min);
  const float fine[3] = {0.5f, -0.5f, 0.0f};
  env.Step(fine, obs.data());
  EXPECT_EQ(env.info().flags & (kActionClipped | kActionInvalid), 0u);
}

TEST_F(DroneEnvTest, NonFiniteStateTruncatesTheEpisodeAndIsFlagged) {
  DroneEnv env(SharedScene(), TestConfig(), 3);
  std::vector<float> obs(3);
  env.Reset(obs.data());
  env.mutable_data()->qvel[0] = std::numeric_limits<double>::quiet_NaN();
  const float action[3] = {0, 0, 0};
  const StepResult r = env.Step(action, obs.data());
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_TRUE(env.info().flags & kDiverged);
  EXPECT_EQ(r.reward, 0.0);
  for (float v : obs) EXPECT_TRUE(std::isfinite(v));
  // The env is usable again after a reset.
  env.Reset(obs.data());
  EXPECT_FALSE(env.Step(action, obs.data()).truncated);
}

TEST_F(DroneEnvTest, RatesThatDoNotDivideAreRejectedWithTheirKey) {
  EnvConfig c = TestConfig();
  c.task.agent_rate_hz = 30.0;
  try {
    DroneEnv env(SharedScene(), c, 0);
    FAIL();
  } catch (const airpilot::BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("task.agent_rate_hz"), std::string::npos) << e.what();
  }
  c = TestConfig();
  c.cascade.position_loop_hz = 300.0;  // does not divide 500 Hz
  EXPECT_THROW(DroneEnv(SharedScene(), c, 0), airpilot::BadInputError);
}

// The physics steps per agent step are bounded (kMaxPhysicsStepsPerAgentStep): the default model
// takes 20; a timestep that needs more, or is not positive, is refused before anything else.
TEST_F(DroneEnvTest, APhysicsRateBeyondTheStepBoundIsRejected) {
  const EnvConfig c = TestConfig();
  EXPECT_EQ(c.task.agent_rate_hz * kMaxPhysicsStepsPerAgentStep, 25000.0);
  EXPECT_TRUE(ValidateRates(c, 25000.0).empty());  // 1000 steps: the bound itself
  for (const double rate :
       {25000.0 * 1.01, 1e12, -500.0, std::numeric_limits<double>::infinity()}) {
    const std::vector<ParamError> errors = ValidateRates(c, rate);
    ASSERT_EQ(errors.size(), 1u) << rate;  // the loop-rate checks wait for a usable timestep
    EXPECT_EQ(errors[0].key, "model.timestep") << rate;
    EXPECT_NE(errors[0].message.find("<option timestep="), std::string::npos) << errors[0].message;
  }
  EXPECT_NE(ValidateRates(c, 1e12)[0].message.find("4e+10 physics steps per agent step"),
            std::string::npos);
  EXPECT_EQ(ValidateRates(c, 1e12)[0].related, std::vector<std::string>{"task.agent_rate_hz"});
}

// Save at step k, fly on, restore, fly the same actions again: bit for bit the same, with every
// disturbance on so that RNG, wind, sensor and randomisation state are all part of the test.
TEST_F(DroneEnvTest, SaveRestoreReplaysBitForBit) {
  EnvConfig c = TestConfig();
  c.disturbances.wind_mode = "random";
  c.disturbances.gusts = "dryden";
  c.disturbances.noise_level = "onboard";
  c.disturbances.latency_s = 0.01;
  c.disturbances.motor_noise_std = 0.02;
  c.disturbances.randomize_mass = 0.1;
  c.disturbances.randomize_inertia = 0.1;
  c.disturbances.randomize_motor_constant = 0.05;
  c.task.settle_steps = 5;
  c.task.tolerance = 0.5;
  DroneEnv env(SharedScene(), c, 11);
  std::vector<float> obs(3);
  env.Reset(obs.data());
  Rng action_rng(5);
  auto act = [&](float* a) {
    for (int i = 0; i < 3; ++i) a[i] = static_cast<float>(action_rng.Uniform(-1, 1));
  };
  float a[3];
  for (int k = 0; k < 50; ++k) {
    act(a);
    env.Step(a, obs.data());
  }
  EnvSnapshot snapshot;
  env.Save(snapshot);
  const Rng saved_actions = action_rng;
  std::vector<float> first, second;
  std::vector<double> first_pos, second_pos;
  for (int k = 0; k < 200; ++k) {
    act(a);
    const StepResult r = env.Step(a, obs.data());
    first.insert(first.end(), obs.begin(), obs.end());
    first.push_back(static_cast<float>(r.reward));
    for (int i = 0; i < 3; ++i) first_pos.push_back(env.position()[i]);
    if (r.terminated || r.truncated) env.Reset(obs.data());
  }
  env.Restore(snapshot);
  action_rng = saved_actions;
  for (int k = 0; k < 200; ++k) {
    act(a);
    const StepResult r = env.Step(a, obs.data());
    second.insert(second.end(), obs.begin(), obs.end());
    second.push_back(static_cast<float>(r.reward));
    for (int i = 0; i < 3; ++i) second_pos.push_back(env.position()[i]);
    if (r.terminated || r.truncated) env.Reset(obs.data());
  }
  EXPECT_EQ(first, second);
  EXPECT_EQ(first_pos, second_pos);
}

TEST_F(DroneEnvTest, RandomisationDrawsMassPerEpisodeWithinItsBounds) {
  EnvConfig c = TestConfig();
  c.disturbances.randomize_mass = 0.2;
  DroneEnv env(SharedScene(), c, 4);
  std::vector<float> obs(3);
  double lo = 1e9, hi = -1e9;
  for (int e = 0; e < 20; ++e) {
    env.Reset(obs.data());
    const double mass = env.mj_model()->body_mass[env.quadrotor_model().ids().body];
    lo = std::min(lo, mass);
    hi = std::max(hi, mass);
  }
  EXPECT_GE(lo, 1.5 * 0.8);
  EXPECT_LE(hi, 1.5 * 1.2);
  EXPECT_GT(hi - lo, 0.1);
}

TEST_F(DroneEnvTest, CrashIntoTheFloorTerminates) {
  EnvConfig c = TestConfig();
  c.task.action_mode = "position";
  DroneEnv env(SharedScene(), c, 4);
  std::vector<float> obs(3);
  env.Reset(obs.data());
  const float down[3] = {0.0f, 0.0f, -1.0f};  // below the floor: clipped to the arena's z = 0
  StepResult r;
  int k = 0;
  for (; k < 500 && !r.terminated; ++k) r = env.Step(down, obs.data());
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(env.info().flags & kCrashed);
  EXPECT_TRUE(env.info().flags & kLegDone);
  EXPECT_TRUE(env.info().leg.crashed);
  EXPECT_FALSE(env.info().leg.settled);
}

}  // namespace
}  // namespace airpilot

namespace airpilot {
namespace {

// "Randomised" for the disturbances that are per episode: latency, noise level, gust intensity.
TEST_F(DroneEnvTest, RandomisedDisturbancesChangePerEpisodeWithinTheirBounds) {
  EnvConfig c = testing::TestConfig();
  c.disturbances.noise_level = "onboard";
  c.disturbances.noise_randomize = true;
  c.disturbances.latency_s = 0.02;  // 10 physics steps
  c.disturbances.latency_randomize = true;
  c.disturbances.gusts = "dryden";
  c.disturbances.turbulence_intensity = "random";
  DroneEnv env(testing::SharedScene(), c, 8);
  std::vector<float> obs(3);
  std::set<int> latencies;
  std::set<double> intensities, noise;
  for (int e = 0; e < 40; ++e) {
    env.Reset(obs.data());
    const int k = env.drone_state().sensors.latency_steps();
    EXPECT_GE(k, 0);
    EXPECT_LE(k, 10);
    latencies.insert(k);
    noise.insert(env.drone_state().sensors.noise().position);
    EXPECT_LE(env.drone_state().sensors.noise().position, 0.05);
    intensities.insert(env.drone_state().wind.turbulence().wind_speed_20ft());
  }
  EXPECT_GT(latencies.size(), 3u);
  EXPECT_GT(noise.size(), 30u);
  EXPECT_EQ(intensities.size(), 3u);
}

}  // namespace
}  // namespace airpilot

namespace airpilot {
namespace {

// The scene model is megabytes (textures): envs share it unless their mass or inertia differ.
TEST_F(DroneEnvTest, EnvsShareTheModelUnlessMassOrInertiaVary) {
  const auto model = testing::SharedScene();
  DroneEnv shared(model, testing::TestConfig(), 1);
  EXPECT_EQ(shared.mj_model(), model->model());
  EnvConfig c = testing::TestConfig();
  c.disturbances.randomize_inertia = 0.1;
  DroneEnv own(model, c, 1);
  EXPECT_NE(own.mj_model(), model->model());
  c = testing::TestConfig();
  c.model.mass_set = "clover-cad";
  DroneEnv cad(model, c, 1);
  std::vector<float> obs(3);
  cad.Reset(obs.data());
  EXPECT_DOUBLE_EQ(cad.mj_model()->body_mass[model->ids().body], 0.7);
  EXPECT_DOUBLE_EQ(model->model()->body_mass[model->ids().body], 1.5) << "shared model untouched";
}

}  // namespace
}  // namespace airpilot
