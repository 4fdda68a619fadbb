// The drone flown over MAVLink: commands and setpoints in, LOCAL_POSITION_NED out.
#include "mavlink/sitl/sitl_vehicle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "envs/frames.h"
#include "mavlink/parser.h"
#include "tests/envs/mujoco_test_support.h"
#include "tests/mavlink/mavlink_test_support.h"

namespace airpilot::mavlink {
namespace {

class SitlVehicleTest : public airpilot::testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    const EnvConfig c = airpilot::testing::TestConfig();
    auto drone = SitlVehicle::MakeDrone(airpilot::testing::SharedScene(), c.model, c.cascade,
                                        c.disturbances);
    drone->Seed(1);
    Rng rng;
    drone->Reset(home_, rng);
    vehicle_ = std::make_unique<SitlVehicle>(std::move(drone), Px4Endpoint::Params{}, home_,
                                             c.task.agent_rate_hz);
  }

  std::vector<Packet> Send(const Frame& f) {
    const auto in = Parse({f});
    EXPECT_EQ(in.size(), 1u);
    std::vector<Frame> out;
    vehicle_->Handle(in.at(0), &out);
    return Parse(out);
  }
  static std::vector<Packet> Parse(const std::vector<Frame>& frames) {
    return testing::ParsePackets(frames);
  }
  int Command(uint16_t command, float p1 = 0, float p2 = 0) {
    for (const Packet& p : Send(gcs_(testing::CommandTo(command, p1, p2)))) {
      if (auto ack = Decode<CommandAck>(p)) return ack->result;
    }
    return -1;
  }
  // Flies for `seconds`, streaming a north velocity setpoint each step when asked; returns the
  // last LOCAL_POSITION_NED.
  LocalPositionNed Fly(double seconds, bool stream) {
    LocalPositionNed last;
    const double end = vehicle_->time() + seconds;
    while (vehicle_->time() < end - 1e-9) {
      if (stream) {
        SetPositionTargetLocalNed s;
        s.target_system = 1;
        s.target_component = 1;
        s.type_mask = mav::kMaskVelocityYaw;
        s.vx = 1;
        s.yaw = 0;  // facing north
        Send(gcs_(s));
      }
      std::vector<Frame> out;
      const DroneStepResult r = vehicle_->Step(&out);
      EXPECT_FALSE(r.diverged);
      for (const Packet& p : Parse(out)) {
        if (auto l = Decode<LocalPositionNed>(p)) last = *l;
      }
    }
    return last;
  }

  // On the floor: the collision box's half height (models/airframes/clover4/clover4.xml).
  const Eigen::Vector3d home_{0, 0, 0.0625};
  Encoder gcs_{255, 190};
  std::unique_ptr<SitlVehicle> vehicle_;
};

TEST_F(SitlVehicleTest, TakesOffFliesOffboardNorthHoldsOnStreamLossAndLands) {
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  ASSERT_EQ(Command(mav::kCmdNavTakeoff), mav::kResultAccepted);
  LocalPositionNed l = Fly(6, false);
  EXPECT_NEAR(l.z, -SitlVehicle::kTakeoffAltitude, 0.15);  // NED: up is negative
  EXPECT_NEAR(l.x, 0, 0.1);

  Fly(1.2, true);  // a stream before OFFBOARD
  ASSERT_EQ(Command(mav::kCmdDoSetMode, 129, mav::kPx4MainOffboard), mav::kResultAccepted);
  const float x0 = Fly(0.04, true).x;
  l = Fly(3, true);
  EXPECT_GT(l.x - x0, 2.0);  // north at about 1 m/s
  EXPECT_NEAR(l.vx, 1.0, 0.2);
  EXPECT_NEAR(l.y, 0, 0.2);
  EXPECT_NEAR(vehicle_->drone().velocity().y(), 1.0, 0.2);  // ENU: north is +y

  // The stream stops: after COM_OF_LOSS_T the failsafe holds where it is.
  l = Fly(2.5, false);
  EXPECT_TRUE(vehicle_->endpoint().in_failsafe());
  EXPECT_EQ(vehicle_->endpoint().mode(), kModeHold);
  const float stopped_x = l.x;
  l = Fly(3, false);  // it brakes, comes back to where the hold began and stays
  EXPECT_NEAR(l.vx, 0, 0.15);
  EXPECT_NEAR(l.x, stopped_x, 1.5);

  ASSERT_EQ(Command(mav::kCmdNavLand), mav::kResultAccepted);
  l = Fly(6, false);
  EXPECT_NEAR(l.z, 0, SitlVehicle::kLandedHeight);
  Fly(2.5, false);
  EXPECT_FALSE(vehicle_->endpoint().armed());  // COM_DISARM_LAND after the landing
}

TEST_F(SitlVehicleTest, TheResetCommandPutsTheDroneWhereItIsToldAndKeepsItsMode) {
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  ASSERT_EQ(Command(mav::kCmdNavTakeoff), mav::kResultAccepted);
  Fly(2, false);
  // 3 m north, 4 m east, 2 m up (NED z -2) from home.
  CommandLong reset;
  reset.target_system = 1;
  reset.target_component = 1;
  reset.command = SitlVehicle::kCmdResetEpisode;
  reset.param1 = 3;
  reset.param2 = 4;
  reset.param3 = -2;
  const double before = vehicle_->time();
  int result = -1;
  std::optional<LocalPositionNed> at;
  bool attitude = false;
  for (const Packet& p : Send(gcs_(reset))) {
    if (auto ack = Decode<CommandAck>(p)) result = ack->result;
    if (auto l = Decode<LocalPositionNed>(p)) {
      EXPECT_NE(result, -1) << "the new state follows the ACK";
      at = l;
    }
    attitude |= p.msgid == Attitude::kId;
  }
  EXPECT_EQ(result, mav::kResultAccepted);
  // The new state at once, without a step: a client starts from it.
  ASSERT_TRUE(at.has_value());
  EXPECT_NEAR(at->x, 3, 1e-6);
  EXPECT_NEAR(at->y, 4, 1e-6);
  EXPECT_NEAR(at->z, -2, 1e-6);
  EXPECT_EQ(at->vx, 0);
  EXPECT_TRUE(attitude);
  EXPECT_EQ(vehicle_->time(), before);  // the vehicle's clock goes on (the drone's restarts)
  EXPECT_NEAR(vehicle_->drone().position().x(), 4, 1e-9);  // ENU: east
  EXPECT_NEAR(vehicle_->drone().position().y(), 3, 1e-9);  // north
  EXPECT_NEAR(vehicle_->drone().position().z(), home_.z() + 2, 1e-9);
  EXPECT_TRUE(vehicle_->endpoint().armed());
  EXPECT_EQ(vehicle_->endpoint().mode(), kModeTakeoff);
  // Takeoff climbs on to 2.5 m above home from there; north and east stay; the streams go on.
  const LocalPositionNed l = Fly(4, false);
  EXPECT_GT(l.time_boot_ms, static_cast<uint32_t>(before * 1000) + 3900);
  EXPECT_NEAR(l.x, 3, 0.1);
  EXPECT_NEAR(l.y, 4, 0.1);
  EXPECT_NEAR(l.z, -SitlVehicle::kTakeoffAltitude, 0.15);
}

// `sitl --mocap`: after every physics step the TRUE state (not the sensors') as ODOMETRY
// (MOCAP, LOCAL_NED / BODY_FRD), stamped with the step's end and sent before its telemetry;
// without it none.
TEST_F(SitlVehicleTest, MocapSendsTheTrueStateAfterEveryPhysicsStepBeforeItsTelemetry) {
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  ASSERT_EQ(Command(mav::kCmdNavTakeoff), mav::kResultAccepted);
  Fly(1, false);  // climbing: the measurement (a step older) differs from the truth
  std::vector<Frame> out;
  vehicle_->Step(&out);
  for (const Packet& p : Parse(out)) EXPECT_NE(p.msgid, Odometry::kId) << "without --mocap";
  vehicle_->set_mocap(true);
  const double start = vehicle_->time();
  std::vector<Odometry> odometry;
  std::optional<LocalPositionNed> position;
  bool position_after_its_truth = true;
  for (int k = 0; k < vehicle_->steps_per_period(); ++k) {
    out.clear();
    vehicle_->SubStep(&out);
    const auto packets = Parse(out);
    ASSERT_FALSE(packets.empty());
    EXPECT_EQ(packets[0].msgid, Odometry::kId) << "the truth before the step's telemetry";
    for (const Packet& p : packets) {
      if (auto o = Decode<Odometry>(p)) odometry.push_back(*o);
      if (auto l = Decode<LocalPositionNed>(p)) {
        position = l;
        position_after_its_truth &=
            !odometry.empty() && odometry.back().time_usec == uint64_t{l->time_boot_ms} * 1000;
      }
    }
  }
  ASSERT_EQ(odometry.size(), static_cast<size_t>(vehicle_->steps_per_period()));
  EXPECT_TRUE(position_after_its_truth);
  const Odometry& o = odometry.back();
  EXPECT_EQ(o.time_usec, static_cast<uint64_t>(std::llround(vehicle_->time() * 1e6)));
  EXPECT_EQ(o.time_usec - odometry.front().time_usec,
            static_cast<uint64_t>(std::llround((vehicle_->time() - start) * 1e6)) -
                static_cast<uint64_t>(std::llround(vehicle_->physics_dt() * 1e6)));
  EXPECT_EQ(o.estimator_type, mav::kEstimatorTypeMocap);
  EXPECT_EQ(o.frame_id, mav::kFrameLocalNed);
  EXPECT_EQ(o.child_frame_id, mav::kFrameBodyFrd);
  // The truth, NED from home, to float32.
  const Eigen::Vector3d p = vehicle_->drone().position() - home_;  // ENU
  EXPECT_EQ(o.x, static_cast<float>(p.y()));
  EXPECT_EQ(o.y, static_cast<float>(p.x()));
  EXPECT_EQ(o.z, static_cast<float>(-p.z()));
  EXPECT_EQ(o.vz, static_cast<float>(-vehicle_->drone().velocity().z()));
  const Eigen::Quaterniond q = frames::EnuFluToNedFrd(vehicle_->drone().attitude());
  EXPECT_EQ(o.q[0], static_cast<float>(q.w()));
  EXPECT_EQ(o.q[3], static_cast<float>(q.z()));
  // Not the telemetry: that is the measurement, taken at the step's start.
  ASSERT_TRUE(position.has_value());
  EXPECT_NE(position->z, o.z);
  EXPECT_NEAR(position->z, o.z, 0.05);  // a step and the sensor noise apart
}

// The streams leave at their own rates, stamped with the physics step they come from, not
// once per agent period: ATTITUDE at PX4's 100 Hz is 4 per 25 Hz period, 10 ms apart. At 50 Hz
// (what `airpilot fly` asks for) each period's last LOCAL_POSITION_NED is of the period's end,
// which is what fly's pacing in lockstep waits for.
TEST_F(SitlVehicleTest, StreamsLeaveAtTheirRatesFromThePhysicsStepsNotOncePerPeriod) {
  ASSERT_EQ(vehicle_->steps_per_period(), 20);  // 500 Hz physics, 25 Hz agent
  std::vector<uint32_t> attitude_ms, position_ms;
  std::vector<uint32_t> last_position_ms;  // per period
  auto fly = [&](int periods) {
    attitude_ms.clear();
    position_ms.clear();
    last_position_ms.clear();
    for (int i = 0; i < periods; ++i) {
      std::vector<Frame> out;
      vehicle_->Step(&out);
      for (const Packet& p : Parse(out)) {
        if (auto a = Decode<Attitude>(p)) attitude_ms.push_back(a->time_boot_ms);
        if (auto l = Decode<LocalPositionNed>(p)) position_ms.push_back(l->time_boot_ms);
      }
      if (!position_ms.empty()) last_position_ms.push_back(position_ms.back());
    }
  };
  fly(1);  // the first tick sends every stream at once
  fly(25);
  ASSERT_EQ(attitude_ms.size(), 100u);  // 1 s at 100 Hz
  for (size_t i = 1; i < attitude_ms.size(); ++i) {
    EXPECT_EQ(attitude_ms[i] - attitude_ms[i - 1], 10u) << i;
  }
  EXPECT_EQ(position_ms.size(), 30u);  // 30 Hz: at the first physics step past each 33.3 ms
  CommandLong c = testing::CommandTo(mav::kCmdSetMessageInterval, LocalPositionNed::kId, 20000);
  Send(gcs_(c));
  fly(1);
  fly(10);
  ASSERT_EQ(position_ms.size(), 20u);
  for (size_t i = 0; i < last_position_ms.size(); ++i) {
    EXPECT_EQ(last_position_ms[i], static_cast<uint32_t>(std::lround(vehicle_->time() * 1e3)) -
                                       40 * (last_position_ms.size() - 1 - i));
  }
  // Asked for faster than the physics rate (1 kHz), ATTITUDE comes at every physics step.
  c.param1 = Attitude::kId;
  c.param2 = 1000;
  Send(gcs_(c));
  fly(1);
  fly(2);
  EXPECT_EQ(attitude_ms.size(), 40u);  // 2 periods of 20 physics steps
}

// Disarmed, PX4's motors stop: standing on the floor the rotors spin down from the reset's
// hover speed; armed, they spin up and it takes off; disarmed in the air (forced), it falls.
TEST_F(SitlVehicleTest, DisarmedTheMotorsAreCutAndInTheAirItFalls) {
  Fly(1, false);
  EXPECT_TRUE(vehicle_->drone().motors_cut());
  EXPECT_LT(vehicle_->drone().state().motors.rot_velocity().maxCoeff(), 1.0);  // rad/s: stopped
  EXPECT_NEAR(vehicle_->drone().position().z(), home_.z(), 0.01);
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  ASSERT_EQ(Command(mav::kCmdNavTakeoff), mav::kResultAccepted);
  LocalPositionNed l = Fly(6, false);
  EXPECT_FALSE(vehicle_->drone().motors_cut());
  EXPECT_NEAR(l.z, -SitlVehicle::kTakeoffAltitude, 0.15);
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 0), mav::kResultTemporarilyRejected);  // in air
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 0, 21196), mav::kResultAccepted);      // forced
  l = Fly(0.3, false);
  EXPECT_GT(l.vz, 1.5);  // NED: falling (g x 0.3 s is 2.9 m/s, less the rotors spinning down)
  Fly(1.5, false);
  EXPECT_LT(vehicle_->drone().position().z() - home_.z(), 0.3);  // down on the floor
}

}  // namespace
}  // namespace airpilot::mavlink
