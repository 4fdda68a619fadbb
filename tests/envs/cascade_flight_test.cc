// Closed-loop flights of the whole cascade on the MuJoCo Clover: the PX4 behaviours a user
// relies on (position step, hover, offboard velocity, tilt recovery, yaw, wind).
#include <gtest/gtest.h>

#include <cmath>

#include "envs/drone_env.h"
#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

using Eigen::Vector3d;
using testing::MujocoTest;
using testing::SharedScene;
using testing::TestConfig;

class CascadeFlightTest : public MujocoTest {
 protected:
  // Flies `seconds` with a constant action; returns the max over time of f(env).
  template <class F>
  double Fly(DroneEnv& env, const std::array<float, 3>& action, double seconds, F&& track) {
    std::vector<float> obs(env.observation_size());
    double worst = -1e300;
    const int steps = static_cast<int>(seconds * env.config().task.agent_rate_hz);
    for (int k = 0; k < steps; ++k) {
      const StepResult r = env.Step(action.data(), obs.data());
      worst = std::max(worst, track(env));
      EXPECT_FALSE(r.terminated) << "crashed or left the arena at step " << k;
      if (r.terminated) break;
    }
    return worst;
  }
  EnvConfig PositionConfig() {
    EnvConfig c = TestConfig();
    c.task.action_mode = "position";
    c.task.random_targets = false;
    c.task.episode_steps = 100000;
    return c;
  }
};

TEST_F(CascadeFlightTest, HoverHoldsAtTheStart) {
  DroneEnv env(SharedScene(), PositionConfig(), 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  const Vector3d start = env.position();
  const double worst = Fly(env, {0.0f, 0.0f, 1.0f}, 10.0,
                           [&](const DroneEnv& e) { return (e.position() - start).norm(); });
  EXPECT_LT(worst, 0.01);
}

TEST_F(CascadeFlightTest, OneMetreStepSettlesWithBoundedOvershoot) {
  DroneEnv env(SharedScene(), PositionConfig(), 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  const double max_x =
      Fly(env, {1.0f, 0.0f, 1.0f}, 8.0, [](const DroneEnv& e) { return e.position().x(); });
  EXPECT_LT(max_x - 1.0, 0.25) << "overshoot of a 1 m step";
  EXPECT_GT(max_x, 0.97);
  EXPECT_LT((env.position() - Vector3d(1, 0, 1)).norm(), 0.03);
  EXPECT_LT(env.velocity().norm(), 0.05);
}

TEST_F(CascadeFlightTest, OffboardVelocitySetpointIsTracked) {
  EnvConfig c = TestConfig();
  c.task.action_mode = "velocity";
  c.task.episode_steps = 100000;
  DroneEnv env(SharedScene(), c, 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  Fly(env, {0.5f, -0.25f, 0.0f}, 4.0, [](const DroneEnv&) { return 0.0; });
  EXPECT_NEAR(env.velocity().x(), 0.5, 0.03);
  EXPECT_NEAR(env.velocity().y(), -0.25, 0.03);
  EXPECT_NEAR(env.velocity().z(), 0.0, 0.03);
}

TEST_F(CascadeFlightTest, RecoversFromSixtyDegreeTilt) {
  DroneEnv env(SharedScene(), PositionConfig(), 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  // 60 degrees of roll at 2 m, at rest: the attitude loop must bring it back level.
  mjData* d = env.mutable_data();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 3, Vector3d::UnitX()));
  d->qpos[2] = 2.0;
  d->qpos[3] = q.w(), d->qpos[4] = q.x(), d->qpos[5] = q.y(), d->qpos[6] = q.z();
  // Level again within 0.4 s (the attitude loop), then the position loop brakes the sideways
  // speed the tilt built up and brings the drone back.
  double min_tilt = 90.0;
  Fly(env, {0.0f, 0.0f, 2.0f}, 0.4, [&](const DroneEnv& e) {
    min_tilt = std::min(min_tilt, e.tilt_deg());
    return 0.0;
  });
  EXPECT_LT(min_tilt, 5.0);
  const double lowest =
      -Fly(env, {0.0f, 0.0f, 2.0f}, 15.0, [](const DroneEnv& e) { return -e.position().z(); });
  EXPECT_GT(lowest, 1.9) << "altitude held while recovering";
  EXPECT_LT(env.tilt_deg(), 1.0);
  EXPECT_LT((env.position() - Vector3d(0, 0, 2)).norm(), 0.05);
}

TEST_F(CascadeFlightTest, YawSetpointIsReachedWithTheRightSign) {
  EnvConfig c = PositionConfig();
  c.task.yaw = M_PI / 2;  // ENU: nose north
  DroneEnv env(SharedScene(), c, 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  Fly(env, {0.0f, 0.0f, 1.0f}, 6.0, [](const DroneEnv&) { return 0.0; });
  const Vector3d nose = env.attitude() * Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(nose.y(), nose.x()), M_PI / 2, 0.03);
  EXPECT_LT((env.position() - Vector3d(0, 0, 1)).norm(), 0.05);
}

TEST_F(CascadeFlightTest, WindPushesTheDroneDownwindAndItLeansIntoIt) {
  EnvConfig c = PositionConfig();
  c.disturbances.wind_mode = "constant";
  c.disturbances.wind_velocity = {5.0, 0.0, 0.0};  // from the west, blowing east
  DroneEnv env(SharedScene(), c, 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  const double max_east =
      Fly(env, {0.0f, 0.0f, 1.0f}, 25.0, [](const DroneEnv& e) { return e.position().x(); });
  EXPECT_GT(max_east, 0.3) << "pushed downwind";
  EXPECT_LT(std::abs(env.position().y()), 0.02);
  // Holding against an east wind needs thrust pointing west: body z leans to -x.
  const Vector3d body_z = env.attitude() * Vector3d::UnitZ();
  EXPECT_LT(body_z.x(), -0.1);
  EXPECT_LT(std::abs(env.position().x()), 0.05) << "the integrator brings it back";
}

TEST_F(CascadeFlightTest, FixedGainLawFliesToThePaperTarget) {
  EnvConfig c = TestConfig();
  c.task.random_targets = false;
  c.task.episode_steps = 100000;
  DroneEnv env(SharedScene(), c, 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  // Kp at mid-range, Ki at minimum, Kd at minimum: Eq. 6/7 with a 1 m/s limit.
  bool settled = false;
  const std::array<float, 3> action = {0.0f, -1.0f, -1.0f};
  for (int k = 0; k < 1000 && !settled; ++k) {
    env.Step(action.data(), obs.data());
    settled = env.info().flags & kSettled;
  }
  ASSERT_TRUE(settled);
  const LegMetrics& leg = env.info().leg;
  EXPECT_NEAR(leg.distance_m, std::sqrt(25 + 25 + 0.25), 1e-9);
  EXPECT_GT(leg.effective_speed_mps, 0.5);
  EXPECT_LT(leg.effective_speed_mps, 1.0) << "Eq. 7 caps the speed at 1 m/s";
  EXPECT_LT(leg.nav_error_m, 0.1);
}

}  // namespace
}  // namespace airpilot
