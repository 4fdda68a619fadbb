// The drone flown over MAVLink: commands and setpoints in, LOCAL_POSITION_NED out.
#include "mavlink/sitl/sitl_vehicle.h"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "mavlink/parser.h"
#include "tests/envs/mujoco_test_support.h"

namespace airpilot::mavlink {
namespace {

class SitlVehicleTest : public airpilot::testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    const EnvConfig c = airpilot::testing::TestConfig();
    auto drone = std::make_unique<Drone>(airpilot::testing::SharedScene(), c.model, c.cascade,
                                         c.disturbances, c.task.agent_rate_hz);
    drone->Seed(1);
    Rng rng;
    drone->Reset(home_, rng);
    vehicle_ = std::make_unique<SitlVehicle>(std::move(drone), Px4Endpoint::Params{}, home_);
  }

  std::vector<Packet> Send(const Frame& f) {
    Parser parser;
    parser.Push(f.span());
    Packet p;
    EXPECT_TRUE(parser.Next(&p));
    std::vector<Frame> out;
    vehicle_->Handle(p, &out);
    return Parse(out);
  }
  static std::vector<Packet> Parse(const std::vector<Frame>& frames) {
    Parser parser;
    std::vector<Packet> packets;
    for (const Frame& f : frames) {
      parser.Push(f.span());
      Packet p;
      while (parser.Next(&p)) packets.push_back(p);
    }
    return packets;
  }
  int Command(uint16_t command, float p1 = 0, float p2 = 0) {
    CommandLong c;
    c.target_system = 1;
    c.target_component = 1;
    c.command = command;
    c.param1 = p1;
    c.param2 = p2;
    for (const Packet& p : Send(gcs_(c))) {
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

}  // namespace
}  // namespace airpilot::mavlink
