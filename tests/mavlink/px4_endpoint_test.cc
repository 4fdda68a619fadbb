#include "mavlink/px4_endpoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "mavlink/parser.h"
#include "tests/mavlink/mavlink_test_support.h"

namespace airpilot::mavlink {
namespace {

using testing::CommandTo;

std::vector<Packet> Packets(const std::vector<Frame>& frames) {
  ParserStats stats;
  auto out = testing::ParsePackets(frames, &stats);
  EXPECT_EQ(stats.dropped(), 0u);
  return out;
}

Packet AsPacket(const Frame& f) { return Packets({f}).at(0); }

// A ground station / companion as MAVROS and MAVSDK drive PX4 (reference §8).
class Px4EndpointTest : public ::testing::Test {
 protected:
  Px4EndpointTest() : vehicle_(Px4Endpoint::Params{}) {}

  // Sends a COMMAND_LONG at time t_ and returns the ACK's result.
  int Command(uint16_t command, float p1 = 0, float p2 = 0, float p3 = 0, uint8_t target = 1) {
    return Ack(gcs_(CommandTo(command, p1, p2, p3, target)), command);
  }
  int Ack(const Frame& f, uint16_t command) {
    std::vector<Frame> out;
    vehicle_.Handle(AsPacket(f), t_, &out);
    int result = -1;
    for (const Packet& p : Packets(out)) {
      if (auto ack = Decode<CommandAck>(p)) {
        EXPECT_EQ(ack->command, command);
        EXPECT_EQ(ack->target_system, 255);  // back to the sender
        EXPECT_EQ(ack->target_component, 190);
        EXPECT_EQ(result, -1) << "two ACKs";
        result = ack->result;
      }
    }
    return result;
  }
  void Setpoint(float vx, float vy, float vz, uint8_t frame = mav::kFrameLocalNed) {
    SetPositionTargetLocalNed s;
    s.target_system = 1;
    s.target_component = 1;
    s.coordinate_frame = frame;
    s.type_mask = mav::kMaskVelocityYaw;
    s.vx = vx;
    s.vy = vy;
    s.vz = vz;
    std::vector<Frame> out;
    vehicle_.Handle(AsPacket(gcs_(s)), t_, &out);
    last_out_ = out;
  }
  // Advances to t, ticking at 1 kHz (streaming setpoints at 20 Hz when asked); returns the
  // telemetry sent, by message id.
  std::map<uint32_t, std::vector<Packet>> RunUntil(double t, bool stream) {
    std::map<uint32_t, std::vector<Packet>> sent;
    for (; t_ < t - 1e-9; t_ += 0.001) {
      const long ms = std::lround(t_ * 1000);
      if (stream && ms % 50 == 0) Setpoint(1, 0, -0.5f);
      std::vector<Frame> out;
      vehicle_.Tick(t_, state_, &out);
      for (const Packet& p : Packets(out)) sent[p.msgid].push_back(p);
    }
    return sent;
  }
  Heartbeat LastHeartbeat(const std::map<uint32_t, std::vector<Packet>>& sent) {
    return *Decode<Heartbeat>(sent.at(Heartbeat::kId).back());
  }

  Px4Endpoint vehicle_;
  Encoder gcs_{255, 190};
  VehicleTelemetry state_;
  double t_ = 0;
  std::vector<Frame> last_out_;
};

TEST_F(Px4EndpointTest, SendsAPx4QuadrotorHeartbeatAndTheOnboardLinksRates) {
  const auto sent = RunUntil(1.0, false);
  ASSERT_EQ(sent.at(Heartbeat::kId).size(), 1u);
  const Packet& p = sent.at(Heartbeat::kId)[0];
  EXPECT_EQ(p.sysid, 1);
  EXPECT_EQ(p.compid, 1);
  const Heartbeat hb = *Decode<Heartbeat>(p);
  EXPECT_EQ(hb.type, mav::kTypeQuadrotor);
  EXPECT_EQ(hb.autopilot, mav::kAutopilotPx4);
  EXPECT_EQ(hb.custom_mode, 50593792u);  // AUTO.LOITER: PX4's Hold, where it boots here
  EXPECT_EQ(hb.base_mode, 29);           // custom | stabilize | guided | auto, disarmed
  EXPECT_EQ(hb.system_status, mav::kStateStandby);
  EXPECT_EQ(hb.mavlink_version, 3);
  // PX4's onboard link (MAIN): ATTITUDE 100 Hz, LOCAL_POSITION_NED 30 Hz, ...
  EXPECT_EQ(sent.at(Attitude::kId).size(), 100u);
  EXPECT_EQ(sent.at(AttitudeQuaternion::kId).size(), 50u);
  EXPECT_EQ(sent.at(LocalPositionNed::kId).size(), 30u);
  EXPECT_EQ(sent.at(SysStatus::kId).size(), 5u);
  EXPECT_EQ(sent.at(ExtendedSysState::kId).size(), 5u);
  EXPECT_EQ(sent.at(Timesync::kId).size(), 10u);
  EXPECT_EQ(sent.count(PositionTargetLocalNed::kId), 0u);  // no offboard setpoint yet
}

TEST_F(Px4EndpointTest, SetMessageIntervalChangesAStreamAndRefusesHeartbeatAndUnknownIds) {
  EXPECT_EQ(Command(mav::kCmdSetMessageInterval, LocalPositionNed::kId, 20000),
            mav::kResultAccepted);
  EXPECT_EQ(Command(mav::kCmdSetMessageInterval, Attitude::kId, -1), mav::kResultAccepted);
  EXPECT_EQ(Command(mav::kCmdSetMessageInterval, Heartbeat::kId, 100000), mav::kResultFailed);
  EXPECT_EQ(Command(mav::kCmdSetMessageInterval, 331, 100000), mav::kResultFailed);
  const auto sent = RunUntil(1.0, false);
  EXPECT_EQ(sent.at(LocalPositionNed::kId).size(), 50u);
  EXPECT_EQ(sent.count(Attitude::kId), 0u);
  EXPECT_EQ(Command(mav::kCmdSetMessageInterval, Attitude::kId, 0), mav::kResultAccepted);
  EXPECT_DOUBLE_EQ(vehicle_.StreamInterval(Attitude::kId), 0.01);  // back to the default
}

TEST_F(Px4EndpointTest, OffboardNeedsAFreshStreamWhenArmedAndArmingNeedsItInOffboard) {
  // Disarmed, any mode may be chosen; arming into OFFBOARD without a stream is refused.
  EXPECT_EQ(Command(mav::kCmdDoSetMode, 1, mav::kPx4MainOffboard), mav::kResultAccepted);
  EXPECT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultTemporarilyRejected);
  EXPECT_FALSE(vehicle_.armed());
  // Armed in Hold, OFFBOARD without a stream is TEMPORARILY_REJECTED.
  EXPECT_EQ(Command(mav::kCmdDoSetMode, 1, mav::kPx4MainAuto, mav::kPx4AutoLoiter),
            mav::kResultAccepted);
  EXPECT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  EXPECT_EQ(Command(mav::kCmdDoSetMode, 129, mav::kPx4MainOffboard),
            mav::kResultTemporarilyRejected);
  EXPECT_EQ(vehicle_.mode(), kModeHold);
  // Without CUSTOM_MODE_ENABLED the request is not understood here.
  EXPECT_EQ(Command(mav::kCmdDoSetMode, 0, mav::kPx4MainOffboard), mav::kResultUnsupported);
}

TEST_F(Px4EndpointTest, TheMavrosOrderEntersOffboardAndTheSetpointReachesTheVehicle) {
  RunUntil(1.5, true);  // stream first
  SetMode m;
  m.target_system = 1;
  m.base_mode = 1;
  m.custom_mode = mav::Px4CustomMode(mav::kPx4MainOffboard);
  EXPECT_EQ(Ack(gcs_(m), mav::kCmdDoSetMode), mav::kResultAccepted);  // acked as DO_SET_MODE
  EXPECT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  const auto sent = RunUntil(2.5, true);
  const Heartbeat hb = LastHeartbeat(sent);
  EXPECT_EQ(hb.custom_mode, 393216u);
  EXPECT_EQ(hb.base_mode, 145);  // armed, OFFBOARD
  EXPECT_EQ(hb.system_status, mav::kStateActive);
  const auto sp = vehicle_.setpoint();
  ASSERT_TRUE(sp);
  EXPECT_EQ(sp->velocity[0], 1.0f);
  EXPECT_EQ(sp->velocity[2], -0.5f);
  EXPECT_TRUE(std::isnan(sp->position[0]));  // ignored by the mask: NaN, as PX4 publishes
  // POSITION_TARGET_LOCAL_NED reports it with the ignore bits of its NaN fields.
  const auto target = *Decode<PositionTargetLocalNed>(sent.at(PositionTargetLocalNed::kId).back());
  EXPECT_EQ(target.type_mask, mav::kMaskVelocityYaw);
  EXPECT_EQ(target.vx, 1.0f);
}

TEST_F(Px4EndpointTest, LosingTheStreamHoldsThenReturnsAndTheStreamComingBackRestoresOffboard) {
  RunUntil(1.5, true);
  ASSERT_EQ(Command(mav::kCmdDoSetMode, 1, mav::kPx4MainOffboard), mav::kResultAccepted);
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  state_.landed = false;
  RunUntil(3.0, true);
  const double last = 2.95;  // the last setpoint of the stream
  // Within COM_OF_LOSS_T (1 s) nothing happens.
  RunUntil(last + 0.99, false);
  EXPECT_EQ(vehicle_.mode(), kModeOffboard);
  EXPECT_FALSE(vehicle_.in_failsafe());
  auto sent = RunUntil(last + 1.1, false);
  EXPECT_TRUE(vehicle_.in_failsafe());
  EXPECT_EQ(vehicle_.mode(), kModeHold);  // COM_FAIL_ACT_T in Hold first
  EXPECT_FALSE(vehicle_.setpoint());
  EXPECT_EQ(vehicle_.intended_mode(), kModeOffboard);
  sent = RunUntil(last + 1.0 + 5.1, false);
  EXPECT_EQ(vehicle_.mode(), kModeRtl);  // COM_OBL_RC_ACT 0 (Position) cannot run without RC
  EXPECT_EQ(LastHeartbeat(sent).system_status, mav::kStateCritical);
  RunUntil(t_ + 0.1, true);
  EXPECT_EQ(vehicle_.mode(), kModeOffboard);
  EXPECT_FALSE(vehicle_.in_failsafe());
}

TEST_F(Px4EndpointTest, CommandsForAnotherSystemFailAndUnknownOnesAreUnsupported) {
  EXPECT_EQ(Command(mav::kCmdComponentArmDisarm, 1, 0, 0, 2), mav::kResultFailed);
  EXPECT_FALSE(vehicle_.armed());
  EXPECT_EQ(Command(31000), mav::kResultUnsupported);
  EXPECT_EQ(Command(mav::kCmdComponentArmDisarm, 3), mav::kResultUnsupported);
  EXPECT_EQ(Command(mav::kCmdRequestMessage, ExtendedSysState::kId), mav::kResultAccepted);
  EXPECT_EQ(Command(mav::kCmdRequestMessage, 331), mav::kResultDenied);
}

TEST_F(Px4EndpointTest, AnUnsupportedFrameIsNoProofOfLifeAndBodyVelocityTurnsWithTheHeading) {
  for (int i = 0; i < 30; ++i) {
    Setpoint(1, 0, 0, 7);  // LOCAL_OFFSET_NED: rejected with a STATUSTEXT
    t_ += 0.05;
  }
  ASSERT_EQ(Packets(last_out_).size(), 1u);
  EXPECT_EQ(Packets(last_out_)[0].msgid, StatusText::kId);
  {  // yaw only: invalid, no proof of life either
    SetPositionTargetLocalNed s;
    s.target_system = 1;
    s.type_mask = 0x0FFF & ~1024;
    std::vector<Frame> out;
    vehicle_.Handle(AsPacket(gcs_(s)), t_, &out);
    ASSERT_EQ(Packets(out).size(), 1u);
    EXPECT_EQ(Packets(out)[0].msgid, StatusText::kId);
  }
  EXPECT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  EXPECT_EQ(Command(mav::kCmdDoSetMode, 129, mav::kPx4MainOffboard),
            mav::kResultTemporarilyRejected);
  // Heading east (yaw +90 deg in NED): body forward is east.
  const float h = std::numbers::sqrt2_v<float> / 2;
  state_.q = {h, 0, 0, h};
  std::vector<Frame> ignored;
  vehicle_.Tick(t_, state_, &ignored);
  Setpoint(1, 0, 0, mav::kFrameBodyNed);
  EXPECT_EQ(Command(mav::kCmdDoSetMode, 129, mav::kPx4MainOffboard), mav::kResultAccepted);
  const auto sp = vehicle_.setpoint();
  ASSERT_TRUE(sp);
  EXPECT_NEAR(sp->velocity[0], 0, 1e-6);
  EXPECT_NEAR(sp->velocity[1], 1, 1e-6);
}

TEST_F(Px4EndpointTest, DisarmInTheAirNeedsForceAndAnIdleArmingTimesOut) {
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  state_.landed = false;
  RunUntil(1.0, false);
  EXPECT_EQ(Command(mav::kCmdComponentArmDisarm, 0), mav::kResultTemporarilyRejected);
  EXPECT_EQ(Command(mav::kCmdComponentArmDisarm, 0, 21196), mav::kResultAccepted);
  EXPECT_FALSE(vehicle_.armed());
  // Armed on the ground and never taking off: disarmed after COM_DISARM_PRFLT (10 s).
  state_.landed = true;
  RunUntil(2.0, false);
  ASSERT_EQ(Command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  RunUntil(11.9, false);
  EXPECT_TRUE(vehicle_.armed());
  RunUntil(12.1, false);
  EXPECT_FALSE(vehicle_.armed());
}

TEST_F(Px4EndpointTest, AnswersATimesyncRequestWithItsClock) {
  t_ = 2.5;
  Timesync req;
  req.ts1 = 123456789;
  std::vector<Frame> out;
  vehicle_.Handle(AsPacket(gcs_(req)), t_, &out);
  const auto packets = Packets(out);
  ASSERT_EQ(packets.size(), 1u);
  const Timesync reply = *Decode<Timesync>(packets[0]);
  EXPECT_EQ(reply.tc1, 2500000000);
  EXPECT_EQ(reply.ts1, 123456789);
}

// A second link as PX4 SITL's GCS link (`airpilot sitl --gcs`): its own streams, rates and
// sequence; a command on it acts on the one vehicle and is acknowledged on it alone; its
// SET_MESSAGE_INTERVAL changes its own stream only.
TEST(Px4EndpointLinksTest, EachLinkHasItsStreamsAndACommandOnAnyActsOnTheOneVehicle) {
  Px4Endpoint vehicle(Px4Endpoint::Params{});
  ASSERT_EQ(vehicle.AddLink(LinkMode::kSitlGcs), 1);
  ASSERT_EQ(vehicle.link_count(), 2);
  VehicleTelemetry state;
  std::vector<std::map<uint32_t, std::vector<Packet>>> sent(2);
  double t = 0;
  auto run_until = [&](double end) {
    for (auto& s : sent) s.clear();
    for (; t < end - 1e-9; t += 0.001) {
      std::vector<Frame> out0, out1;
      std::vector<Frame>* outs[] = {&out0, &out1};
      vehicle.Tick(t, state, outs);
      for (const Packet& p : Packets(out0)) sent[0][p.msgid].push_back(p);
      for (const Packet& p : Packets(out1)) sent[1][p.msgid].push_back(p);
    }
  };
  run_until(1.0);
  // Sequence numbers are per link: each starts at 0.
  EXPECT_EQ(sent[0].at(Heartbeat::kId)[0].seq, 0);
  EXPECT_EQ(sent[1].at(Heartbeat::kId)[0].seq, 0);
  EXPECT_EQ(sent[0].at(Attitude::kId).size(), 100u);  // onboard
  EXPECT_EQ(sent[0].at(LocalPositionNed::kId).size(), 30u);
  EXPECT_EQ(sent[1].at(Heartbeat::kId).size(), 1u);  // SITL's GCS link: normal + its -r 50
  EXPECT_EQ(sent[1].at(Attitude::kId).size(), 50u);
  EXPECT_EQ(sent[1].at(AttitudeQuaternion::kId).size(), 50u);
  EXPECT_EQ(sent[1].at(LocalPositionNed::kId).size(), 50u);
  EXPECT_EQ(sent[1].at(SysStatus::kId).size(), 1u);
  EXPECT_EQ(sent[1].count(Timesync::kId), 0u);
  EXPECT_EQ(sent[1].count(SystemTime::kId), 0u);

  Encoder gcs(255, 190);
  auto command = [&](int link, uint16_t cmd, float p1, float p2) {
    std::vector<Frame> out;
    vehicle.Handle(AsPacket(gcs(CommandTo(cmd, p1, p2))), t, &out, link);
    const auto packets = Packets(out);
    EXPECT_EQ(packets.size(), 1u);
    const auto ack = Decode<CommandAck>(packets.at(0));
    EXPECT_TRUE(ack.has_value());
    EXPECT_EQ(ack->target_system, 255);
    return ack->result;
  };
  EXPECT_EQ(command(1, mav::kCmdComponentArmDisarm, 1, 0), mav::kResultAccepted);
  EXPECT_TRUE(vehicle.armed());  // the one vehicle, armed from the GCS link
  EXPECT_EQ(command(1, mav::kCmdSetMessageInterval, LocalPositionNed::kId, 100000),
            mav::kResultAccepted);
  EXPECT_DOUBLE_EQ(vehicle.StreamInterval(LocalPositionNed::kId, 1), 0.1);
  EXPECT_DOUBLE_EQ(vehicle.StreamInterval(LocalPositionNed::kId, 0), 1.0 / 30);
  run_until(2.0);
  EXPECT_EQ(sent[1].at(LocalPositionNed::kId).size(), 10u);
  EXPECT_EQ(sent[0].at(LocalPositionNed::kId).size(), 30u);
  EXPECT_EQ(command(0, mav::kCmdComponentArmDisarm, 0, 0), mav::kResultAccepted);
  EXPECT_FALSE(vehicle.armed());  // and disarmed from the other
  std::vector<Frame> only;
  EXPECT_THROW(vehicle.Tick(t, state, &only), std::logic_error);  // one output per link
}

// Ticks at a simulator's physics steps, whose clock adds up in floating point, meet every
// multiple of a stream's period: 50 Hz at 2 ms steps is every 10th step, never the 11th.
TEST(Px4EndpointLinksTest, AStreamAtPhysicsStepsLeavesOnEveryMultipleOfItsPeriod) {
  Px4Endpoint vehicle(Px4Endpoint::Params{});
  VehicleTelemetry state;
  Encoder gcs(255, 190);
  std::vector<Frame> out;
  vehicle.Handle(
      AsPacket(gcs(CommandTo(mav::kCmdSetMessageInterval, LocalPositionNed::kId, 20000))), 0, &out);
  vehicle.Tick(0, state, &out);  // the first at once, at t = 0
  double t = 0;
  std::vector<int> steps;
  for (int k = 1; k <= 5000; ++k) {
    t += 0.002;  // as MuJoCo's time adds up
    out.clear();
    vehicle.Tick(t, state, &out);
    for (const Packet& p : Packets(out)) {
      if (p.msgid == LocalPositionNed::kId) steps.push_back(k);
    }
  }
  ASSERT_EQ(steps.size(), 500u);
  for (size_t i = 0; i < steps.size(); ++i) EXPECT_EQ(steps[i], 10 * static_cast<int>(i + 1));
}

}  // namespace
}  // namespace airpilot::mavlink
