// The bridge's agent step against the env's: for the same state, FlyControl (what `airpilot fly`
// runs on telemetry) builds the observation the env builds and asks for the setpoint the env
// sets, step after step, in every observation set and action mode, across a mission's switch to
// its next waypoint (SetTarget); and the same through the
// MAVLink messages, to their float precision.
#include "mavlink/fly/fly_control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "envs/drone_env.h"
#include "envs/frames.h"
#include "mavlink/codec.h"
#include "mavlink/parser.h"
#include "mavlink/px4_endpoint.h"
#include "tests/envs/mujoco_test_support.h"

namespace airpilot::mavlink {
namespace {

// A deterministic action of the observation, in the env's action mode, that moves the drone.
class ObservationController : public agents::Controller {
 public:
  explicit ObservationController(std::string mode) : mode_(std::move(mode)) {}
  std::string name() const override { return "test"; }
  std::string action_mode() const override { return mode_; }
  void Act(const agents::ControllerInput& in, float* action) override {
    for (int i = 0; i < 3; ++i) {
      const float o = in.observation[i % in.observation_size];
      action[i] = mode_ == "position" ? static_cast<float>(in.target[i]) - 0.1f * o
                                      : 0.4f * o - 0.2f * static_cast<float>(i);
    }
  }

 private:
  std::string mode_;
};

VehicleTelemetry TelemetryOf(const disturbances::Measurement& m, const Eigen::Vector3d& origin) {
  VehicleTelemetry t;
  const Eigen::Vector3d p = frames::EnuToNed(m.position - origin);
  const Eigen::Vector3d v = frames::EnuToNed(m.velocity);
  const Eigen::Quaterniond q = frames::EnuFluToNedFrd(m.attitude);
  const Eigen::Vector3d w = frames::FluToFrd(m.body_rates);
  for (int i = 0; i < 3; ++i) {
    t.position_ned[i] = static_cast<float>(p[i]);
    t.velocity_ned[i] = static_cast<float>(v[i]);
    t.rates_frd[i] = static_cast<float>(w[i]);
  }
  t.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  return t;
}

// The measurement as it reaches `fly`: PX4's LOCAL_POSITION_NED and ATTITUDE of the state,
// encoded by the PX4 endpoint (as `airpilot sitl` sends them) and decoded.
disturbances::Measurement OverMavlink(const disturbances::Measurement& m,
                                      const Eigen::Vector3d& origin) {
  Px4Endpoint endpoint{Px4Endpoint::Params{}};
  std::vector<Frame> out;
  endpoint.SendNow(LocalPositionNed::kId, 1.0, TelemetryOf(m, origin), &out);
  endpoint.SendNow(Attitude::kId, 1.0, TelemetryOf(m, origin), &out);
  Parser parser;
  for (const Frame& f : out) parser.Push(f.span());
  Packet p;
  LocalPositionNed l;
  Attitude a;
  while (parser.Next(&p)) {
    if (auto x = Decode<LocalPositionNed>(p)) l = *x;
    if (auto x = Decode<Attitude>(p)) a = *x;
  }
  return MeasurementOf(l, a, origin);
}

struct Case {
  const char* observation;
  const char* action_mode;
};

class FlyControlTest : public airpilot::testing::MujocoTest,
                       public ::testing::WithParamInterface<Case> {};

TEST_P(FlyControlTest, BuildsTheEnvsObservationAndSetpointForTheSameState) {
  EnvConfig config = airpilot::testing::TestConfig();
  config.task.random_targets = false;
  config.task.observation = GetParam().observation;
  config.task.action_mode = GetParam().action_mode;
  const Eigen::Vector3d target(5, 5, 1.5);
  for (int i = 0; i < 3; ++i) config.task.first_target[i] = target[i];
  DroneEnv env(airpilot::testing::SharedScene(), config, 3);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  FlyControl fly(config.task, target);
  fly.Begin(env.drone_state().measurement);
  ObservationController controller(config.task.action_mode);
  const Eigen::Vector3d origin(0.5, -1.0, 0.05);
  int moved = 0;
  const Eigen::Vector3d second(2, 6, 2);  // a mission's next waypoint, sent at step 20
  for (int step = 0; step < 40; ++step) {
    if (step == 20) {
      env.SetTarget(second, obs.data());
      fly.SetTarget(second);
      ASSERT_EQ(fly.target(), env.target());
      ASSERT_EQ(fly.error_integral(), env.task_state().error_integral);
      ASSERT_EQ(fly.steps(), 0);
    }
    ASSERT_EQ(fly.observation(), obs) << "step " << step;
    // The env's action on its observation, and the bridge's on its own.
    agents::ControllerInput in;
    in.observation = obs.data();
    in.observation_size = env.observation_size();
    in.target = env.target();
    float env_action[3], fly_action[3];
    controller.Act(in, env_action);
    uint32_t flags = 0;
    const TaskSetpoint sp = fly.Act(controller, fly_action, flags);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(fly_action[i], env_action[i]);
    env.Step(env_action, obs.data());
    const DroneState& d = env.drone_state();
    ASSERT_EQ(sp.position, std::string(GetParam().action_mode) == "position");
    ASSERT_EQ(sp.value, sp.position ? d.position_setpoint : d.velocity_setpoint) << step;
    ASSERT_EQ(fly.gains().kp, env.task_state().gains.kp);
    // The setpoint on the wire: PX4's frame, the env's numbers as floats.
    const SetPositionTargetLocalNed msg = SetpointMessage(sp, origin, 0, 1, 1);
    Parser parser;
    parser.Push(Encode(msg, 0, 1, 191).span());
    Packet p;
    ASSERT_TRUE(parser.Next(&p));
    const SetPositionTargetLocalNed got = *Decode<SetPositionTargetLocalNed>(p);
    EXPECT_EQ(got.coordinate_frame, mav::kFrameLocalNed);
    if (sp.position) {
      EXPECT_EQ(got.type_mask, mav::kMaskPositionYaw);
      const Eigen::Vector3d ned = frames::EnuToNed(sp.value - origin);
      EXPECT_EQ(got.x, static_cast<float>(ned.x()));
      EXPECT_EQ(got.z, static_cast<float>(ned.z()));
    } else {
      EXPECT_EQ(got.type_mask, mav::kMaskVelocityYaw);
      const Eigen::Vector3d ned = frames::EnuToNed(d.velocity_setpoint);
      EXPECT_EQ(got.vx, static_cast<float>(ned.x()));
      EXPECT_EQ(got.vy, static_cast<float>(ned.y()));
      EXPECT_EQ(got.vz, static_cast<float>(ned.z()));
    }
    EXPECT_EQ(got.yaw, static_cast<float>(frames::EnuYawToNed(config.task.yaw)));
    // The same state through LOCAL_POSITION_NED and ATTITUDE: the observation to float precision.
    const disturbances::Measurement wire = OverMavlink(d.measurement, origin);
    EXPECT_NEAR((wire.position - d.measurement.position).norm(), 0, 1e-5);
    EXPECT_NEAR((wire.velocity - d.measurement.velocity).norm(), 0, 1e-5);
    EXPECT_NEAR(wire.attitude.angularDistance(d.measurement.attitude), 0, 1e-5);
    fly.Update(d.measurement);
    ASSERT_EQ(fly.error_integral(), env.task_state().error_integral);
    ASSERT_EQ(fly.pe_integral(), env.task_state().pe_integral);
    std::vector<float> wire_obs(obs.size());
    WriteTaskObservation(config.task.ObservationSetKind(), fly.target(), wire, fly.error_integral(),
                         fly.pe_integral(), wire_obs.data());
    for (size_t i = 0; i < obs.size(); ++i) {
      EXPECT_NEAR(wire_obs[i], obs[i], 1e-5 * (1 + std::abs(obs[i]))) << step << " " << i;
    }
    moved += d.measurement.velocity.norm() > 0.05;
  }
  EXPECT_GT(moved, 10) << "the controller should have moved the drone";
  // The second leg's bookkeeping: the env's, from the measured start.
  const LegMetrics leg = fly.Metrics();
  EXPECT_EQ(leg.leg_index, env.task_state().leg.MetricsSoFar(false).leg_index);
  EXPECT_EQ(leg.duration_s, env.task_state().leg.MetricsSoFar(false).duration_s);
  EXPECT_EQ(leg.target, second);
}

INSTANTIATE_TEST_SUITE_P(Modes, FlyControlTest,
                         ::testing::Values(Case{"paper", "gains"}, Case{"rich", "gains"},
                                           Case{"rich", "velocity"}, Case{"paper", "velocity_mps"},
                                           Case{"rich", "position"}),
                         // Readable names (the default prints the pointers' bytes).
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.observation) + "_" +
                                  info.param.action_mode;
                         });

TEST(FlyFramesTest, TelemetryFromTheOriginInTheArena) {
  LocalPositionNed l;
  l.x = 1;  // north
  l.y = 2;  // east
  l.z = -3;
  l.vx = 0.5f;
  Attitude a;
  a.yaw = static_cast<float>(M_PI / 2);  // facing east
  a.rollspeed = 0.1f;
  const disturbances::Measurement m = MeasurementOf(l, a, Eigen::Vector3d(10, 0, 0.5));
  EXPECT_NEAR((m.position - Eigen::Vector3d(12, 1, 3.5)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.velocity - Eigen::Vector3d(0, 0.5, 0)).norm(), 0, 1e-7);
  // Facing east is ENU yaw 0: the body's forward axis is +x, its up axis +z.
  EXPECT_NEAR((m.attitude * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 0, 1e-6);
  EXPECT_NEAR((m.attitude * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-6);
  EXPECT_NEAR(m.body_rates.x(), 0.1, 1e-7);
  EXPECT_NEAR(TiltDeg(m), 0, 1e-4);
  a.roll = static_cast<float>(M_PI / 6);
  EXPECT_NEAR(TiltDeg(MeasurementOf(l, a, Eigen::Vector3d::Zero())), 30, 1e-4);
}

// A mocap ground truth (ODOMETRY, NED / body FRD) in the env's frames; a leg judged on it
// while the observation stays the telemetry's.
TEST(FlyFramesTest, MocapOdometryFromTheOriginAndALegJudgedOnIt) {
  Odometry o;
  o.x = 1;  // north
  o.y = 2;  // east
  o.z = -3;
  o.vy = 0.5f;  // east
  const Eigen::Quaterniond east = frames::EnuFluToNedFrd(Eigen::Quaterniond::Identity());
  o.q = {static_cast<float>(east.w()), static_cast<float>(east.x()), static_cast<float>(east.y()),
         static_cast<float>(east.z())};
  o.rollspeed = 0.1f;
  o.pitchspeed = 0.2f;  // FRD right -> FLU left: -0.2
  const disturbances::Measurement m = MeasurementOf(o, Eigen::Vector3d(10, 0, 0.5));
  EXPECT_NEAR((m.position - Eigen::Vector3d(12, 1, 3.5)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.velocity - Eigen::Vector3d(0.5, 0, 0)).norm(), 0, 1e-7);
  EXPECT_NEAR(m.attitude.angularDistance(Eigen::Quaterniond::Identity()), 0, 1e-6);
  EXPECT_NEAR((m.body_rates - Eigen::Vector3d(0.1, -0.2, 0)).norm(), 0, 1e-7);

  const TaskParams task = airpilot::testing::TestConfig().task;
  const Eigen::Vector3d target(1, 1, 1.5);
  FlyControl judged(task, target), plain(task, target);
  disturbances::Measurement meas;
  meas.position = Eigen::Vector3d(0, 0, 1.5);
  judged.Begin(meas, Eigen::Vector3d(0, 0, 1.5));
  plain.Begin(meas);
  meas.position = Eigen::Vector3d(0.5, 0.5, 1.5);
  judged.Update(meas, Eigen::Vector3d(0.6, 0.6, 1.5), 12.0);
  plain.Update(meas);
  EXPECT_EQ(judged.observation(), plain.observation());  // the controller sees the telemetry
  // The truth's distance, 0.4 * sqrt(2) m from the target, not the telemetry's 0.5 * sqrt(2).
  EXPECT_NEAR(judged.Metrics().final_error_m, 0.4 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(plain.Metrics().final_error_m, 0.5 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(judged.Metrics().max_tilt_deg, 12.0);
  EXPECT_EQ(plain.Metrics().max_tilt_deg, 0.0);
}

}  // namespace
}  // namespace airpilot::mavlink
