// Each shipped airframe flown through the gym, chosen by config only (model.airframe): the hover
// thrust at the hover keyframe, a cascade step response, the allocation round trip with the
// airframe's own geometry, a yaw turn, and every scene loading with it.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "envs/control/control_allocation.h"
#include "envs/drone_env.h"
#include "envs/frames.h"
#include "experiments/config/env_setup.h"

namespace airpilot {
namespace {

using Eigen::Vector3d;

const std::vector<std::string> kAirframes = {"clover4", "x500", "iris"};

EnvConfig Config(const std::string& airframe, std::vector<std::string> sets = {}) {
  sets.push_back("model.airframe=" + airframe);
  return LoadEnvConfig("", sets);
}

// Position mode towards a fixed setpoint, one long episode.
EnvConfig PositionConfig(const std::string& airframe) {
  return Config(airframe, {"task.action_mode=position", "task.random_targets=false",
                           "task.episode_steps=100000"});
}

class AirframeFlightTest : public ::testing::TestWithParam<std::string> {
 protected:
  // Flies `seconds` with a constant action; returns the max over time of f(env).
  template <class F>
  static double Fly(DroneEnv& env, const std::array<float, 3>& action, double seconds, F&& f) {
    std::vector<float> obs(env.observation_size());
    double worst = -1e300;
    const int steps = static_cast<int>(seconds * env.config().task.agent_rate_hz);
    for (int k = 0; k < steps; ++k) {
      const StepResult r = env.Step(action.data(), obs.data());
      worst = std::max(worst, f(env));
      EXPECT_FALSE(r.terminated) << GetParam() << ": crashed or left the arena at step " << k;
      if (r.terminated) break;
    }
    return worst;
  }
};

// At the hover keyframe and after a reset each rotor carries m g / 4: the keyframe's ctrl, the
// rotor speed the reset sets (motor_constant w^2) and the cascade's hover command agree, and a
// position hold stays within a centimetre for 10 s.
TEST_P(AirframeFlightTest, HoverThrustIsAQuarterOfTheWeightPerRotor) {
  const EnvConfig c = PositionConfig(GetParam());
  const auto model = LoadModel(c);
  const mjModel* m = model->model();
  const double weight = model->mass() * -m->opt.gravity[2];
  const int key = model->ids().hover_key;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(m->key_ctrl[key * m->nu + model->ids().actuator[i]], weight / 4, 1e-8);
  }
  DroneEnv env(model, c, 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  const Eigen::Vector4d& w = env.drone_state().motors.rot_velocity();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(model->rotor().motor_constant * w[i] * w[i], weight / 4, 1e-9) << "rotor " << i;
    EXPECT_NEAR(env.mutable_data()->ctrl[model->ids().actuator[i]], weight / 4, 1e-9);
  }
  const Vector3d start = env.position();
  const double worst = Fly(
      env,
      {static_cast<float>(start.x()), static_cast<float>(start.y()), static_cast<float>(start.z())},
      10.0, [&](const DroneEnv& e) { return (e.position() - start).norm(); });
  EXPECT_LT(worst, 0.01);
  // The hover command the cascade holds is the one that carries the weight (MPC_USE_HTE).
  const double u = env.drone_state().motors.HoverCommand(model->mass(), -m->opt.gravity[2]);
  EXPECT_NEAR(env.cascade_outputs().hover_thrust, u, 1e-9);
}

// The PX4 cascade with the airframe's PX4 parameters: a 1 m step settles, with bounded overshoot.
TEST_P(AirframeFlightTest, OneMetreStepOfTheCascadeSettles) {
  const EnvConfig c = PositionConfig(GetParam());
  DroneEnv env(LoadModel(c), c, 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  const double max_x =
      Fly(env, {1.0f, 0.0f, 1.0f}, 8.0, [](const DroneEnv& e) { return e.position().x(); });
  EXPECT_LT(max_x - 1.0, 0.25) << "overshoot of a 1 m step";
  EXPECT_GT(max_x, 0.97);
  EXPECT_LT((env.position() - Vector3d(1, 0, 1)).norm(), 0.03);
  EXPECT_LT(env.velocity().norm(), 0.05);
}

// Yaw through the airframe's spins and moment constant: a quarter turn is reached, the right way.
TEST_P(AirframeFlightTest, YawSetpointIsReachedWithTheRightSign) {
  EnvConfig c = PositionConfig(GetParam());
  c.task.yaw = M_PI / 2;  // ENU: nose north
  DroneEnv env(LoadModel(c), c, 1);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  Fly(env, {0.0f, 0.0f, 1.0f}, 6.0, [](const DroneEnv&) { return 0.0; });
  const Vector3d nose = env.attitude() * Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(nose.y(), nose.x()), M_PI / 2, 0.03);
  EXPECT_LT((env.position() - Vector3d(0, 0, 1)).norm(), 0.05);
}

// The allocator's geometry is the airframe's rotor sites (FRD, from the centre of mass), in PX4's
// quad X order with the spins on the diagonals, and its mix inverts its effectiveness.
TEST_P(AirframeFlightTest, AllocationRoundTripWithItsGeometry) {
  const EnvConfig c = Config(GetParam());
  const auto model = LoadModel(c);
  const mjModel* m = model->model();
  const control::QuadGeometry& g = model->geometry();
  for (int i = 0; i < 4; ++i) {
    const Vector3d site(m->site_pos + 3 * model->ids().rotor_site[i]);
    const Vector3d com(m->body_ipos + 3 * model->ids().body);
    EXPECT_TRUE(g.position_frd[i].isApprox(frames::FluToFrd(site - com), 1e-12));
    EXPECT_EQ(g.spin[i], model->airframe().spin[i]);
  }
  // PX4 quad X (FRD): 1 front-right, 2 rear-left, 3 front-left, 4 rear-right.
  EXPECT_TRUE(g.position_frd[0].x() > 0 && g.position_frd[0].y() > 0);
  EXPECT_TRUE(g.position_frd[1].x() < 0 && g.position_frd[1].y() < 0);
  EXPECT_TRUE(g.position_frd[2].x() > 0 && g.position_frd[2].y() < 0);
  EXPECT_TRUE(g.position_frd[3].x() < 0 && g.position_frd[3].y() > 0);
  EXPECT_EQ(g.spin[0], g.spin[1]);
  EXPECT_EQ(g.spin[2], g.spin[3]);
  EXPECT_EQ(g.spin[0], -g.spin[2]);

  control::ControlAllocation ca(g, c.cascade.CA_ROTOR_CT, c.cascade.CA_ROTOR_KM);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> torque(-0.1, 0.1);
  std::uniform_real_distribution<double> thrust(-0.7, -0.4);
  for (int k = 0; k < 200; ++k) {
    const Vector3d tq(torque(rng), torque(rng), 0.5 * torque(rng));
    const double tz = thrust(rng);
    const Eigen::Vector4d u = ca.Allocate(tq, tz);
    ASSERT_FALSE(ca.saturated()) << k;
    Eigen::Vector4d want;
    want << tq, tz;
    EXPECT_TRUE(ca.ControlFromMotors(u).isApprox(want, 1e-9)) << k;
    EXPECT_TRUE((ca.effectiveness() * u).cwiseProduct(ca.scale()).isApprox(want, 1e-9)) << k;
  }
  // Roll and pitch share one scale however unequal the arms (the Iris's are).
  EXPECT_NEAR(ca.scale()(control::kRoll), ca.scale()(control::kPitch), 1e-15);
}

// Every mission room takes the airframe at load time: the drone in it is the airframe's (its
// mass, its rotor sites), and a hover from the keyframe in the room raises no MuJoCo warning.
TEST_P(AirframeFlightTest, EverySceneLoadsWithIt) {
  const auto own = LoadModel(Config(GetParam()));
  const std::string rooms = std::string(AIRPILOT_SOURCE_DIR) + "/models/scenes";
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(rooms)) {
    const std::string file = entry.path().filename().string();
    if (entry.path().extension() != ".xml" || file == "room_common.xml") continue;
    SCOPED_TRACE(file);
    const auto model = LoadModel(Config(GetParam(), {"model.path=" + entry.path().string()}));
    EXPECT_DOUBLE_EQ(model->mass(), own->mass());
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(model->geometry().position_frd[i].isApprox(own->geometry().position_frd[i]));
    }
    const mjModel* m = model->model();
    mjData* d = mj_makeData(m);
    mj_resetDataKeyframe(m, d, model->ids().hover_key);
    for (int k = 0; k < 500; ++k) mj_step(m, d);  // 1 s
    EXPECT_NEAR(d->qpos[model->ids().qpos_adr + 2], 1.0, 1e-6);
    for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "warning " << w;
    mj_deleteData(d);
    ++loaded;
  }
  EXPECT_EQ(loaded, 6);
}

INSTANTIATE_TEST_SUITE_P(Shipped, AirframeFlightTest, ::testing::ValuesIn(kAirframes),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace airpilot
