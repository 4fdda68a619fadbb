#include "mavlink/codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "mavlink/parser.h"
#include "tests/mavlink/mavlink_test_support.h"

namespace airpilot::mavlink {
namespace {

using testing::Hex;
using testing::MessageText;
using testing::RandomMessage;
using testing::Unhex;

std::vector<Packet> ParseAll(std::span<const uint8_t> bytes, Parser* parser) {
  parser->Push(bytes);
  std::vector<Packet> out;
  Packet p;
  while (parser->Next(&p)) out.push_back(p);
  return out;
}

// The reference's six packets (reference/mavlink-offboard.md §9), which node-mavlink 2.3.0 and
// an independent Python encoder produce byte for byte.
TEST(MavlinkCodec, EncodesTheSixReferencePacketsByteForByte) {
  Heartbeat hb;
  hb.type = mav::kTypeQuadrotor;
  hb.autopilot = mav::kAutopilotPx4;
  hb.base_mode = 129;
  hb.custom_mode = mav::Px4CustomMode(mav::kPx4MainOffboard);
  hb.system_status = mav::kStateActive;
  hb.mavlink_version = 3;
  EXPECT_EQ(Hex(Encode(hb, 0, 1, 1).span()), "fd09000000010100000000000600020c810403d291");

  SetPositionTargetLocalNed sp;
  sp.time_boot_ms = 1000;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.coordinate_frame = mav::kFrameLocalNed;
  sp.type_mask = mav::kMaskVelocityYaw;
  sp.vx = 1;
  sp.vz = -0.5f;
  sp.yaw = std::numbers::pi_v<float> / 2;
  EXPECT_EQ(Hex(Encode(sp, 1, 255, 190).span()),
            "fd35000001ffbe540000e80300000000000000000000000000000000803f00000000000000bf0000000000"
            "00000000000000db0fc93f00000000c7090101019200");

  CommandLong arm;
  arm.command = mav::kCmdComponentArmDisarm;
  arm.param1 = 1;
  arm.target_system = 1;
  arm.target_component = 1;
  EXPECT_EQ(Hex(Encode(arm, 2, 255, 190).span()),
            "fd20000002ffbe4c00000000803f00000000000000000000000000000000000000000000000090010101"
            "42db");

  CommandLong mode;
  mode.command = mav::kCmdDoSetMode;
  mode.param1 = 1;
  mode.param2 = 6;
  mode.target_system = 1;
  mode.target_component = 1;
  EXPECT_EQ(Hex(Encode(mode, 3, 255, 190).span()),
            "fd20000003ffbe4c00000000803f0000c0400000000000000000000000000000000000000000b0000101"
            "687f");

  CommandAck ack;
  ack.command = mav::kCmdComponentArmDisarm;
  ack.result = mav::kResultAccepted;
  EXPECT_EQ(Hex(Encode(ack, 4, 1, 1).span()), "fd0200000401014d000090014567");

  LocalPositionNed pos;
  pos.time_boot_ms = 5000;
  pos.x = 1;
  pos.y = 2;
  pos.z = -3;
  pos.vx = 0.5f;
  pos.vz = -0.25f;
  EXPECT_EQ(Hex(Encode(pos, 5, 1, 1).span()),
            "fd1c0000050101200000881300000000803f00000040000040c00000003f00000000000080bea642");
}

TEST(MavlinkCodec, DecodesTheReferencePackets) {
  Parser parser;
  const auto bytes = Unhex(
      "fd09000000010100000000000600020c810403d291"
      "fd1c0000050101200000881300000000803f00000040000040c00000003f00000000000080bea642");
  const auto packets = ParseAll(bytes, &parser);
  ASSERT_EQ(packets.size(), 2u);
  const auto hb = Decode<Heartbeat>(packets[0]);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->custom_mode, 393216u);
  EXPECT_EQ(hb->type, 2);
  EXPECT_EQ(hb->autopilot, 12);
  EXPECT_EQ(hb->base_mode, 129);
  EXPECT_EQ(hb->system_status, 4);
  EXPECT_EQ(hb->mavlink_version, 3);
  EXPECT_FALSE(Decode<Heartbeat>(packets[1]));
  const auto pos = Decode<LocalPositionNed>(packets[1]);
  ASSERT_TRUE(pos);
  EXPECT_EQ(packets[1].seq, 5);
  EXPECT_EQ(pos->time_boot_ms, 5000u);
  EXPECT_EQ(pos->z, -3.0f);
  EXPECT_EQ(pos->vz, -0.25f);
}

// The tables give the reference's offsets and lengths (§2): the sort by type size, stable,
// extensions after and unsorted.
TEST(MavlinkCodec, TablesGiveTheWireOrderAndLengthsOfTheReference) {
  auto offset = [](uint32_t id, std::string_view name) {
    for (const FieldInfo& f : FindMessage(id)->fields) {
      if (f.name == name) return f.offset;
    }
    return -1;
  };
  EXPECT_EQ(offset(Heartbeat::kId, "custom_mode"), 0);
  EXPECT_EQ(offset(Heartbeat::kId, "type"), 4);
  EXPECT_EQ(offset(Heartbeat::kId, "mavlink_version"), 8);
  EXPECT_EQ(offset(SysStatus::kId, "battery_remaining"), 30);
  EXPECT_EQ(offset(SysStatus::kId, "onboard_control_sensors_present_extended"), 31);
  EXPECT_EQ(offset(CommandLong::kId, "command"), 28);
  EXPECT_EQ(offset(CommandLong::kId, "confirmation"), 32);
  EXPECT_EQ(offset(CommandAck::kId, "progress"), 3);
  EXPECT_EQ(offset(CommandAck::kId, "result_param2"), 4);
  EXPECT_EQ(offset(CommandAck::kId, "target_component"), 9);
  EXPECT_EQ(offset(SetPositionTargetLocalNed::kId, "type_mask"), 48);
  EXPECT_EQ(offset(SetPositionTargetLocalNed::kId, "coordinate_frame"), 52);
  EXPECT_EQ(offset(PositionTargetLocalNed::kId, "coordinate_frame"), 50);
  EXPECT_EQ(offset(StatusText::kId, "text"), 1);
  EXPECT_EQ(offset(StatusText::kId, "chunk_seq"), 53);
  EXPECT_EQ(offset(Timesync::kId, "target_system"), 16);
  // ODOMETRY: by size (uint64, floats and their arrays, then the uint8s), extensions last.
  EXPECT_EQ(offset(Odometry::kId, "x"), 8);
  EXPECT_EQ(offset(Odometry::kId, "q"), 20);
  EXPECT_EQ(offset(Odometry::kId, "velocity_covariance"), 144);
  EXPECT_EQ(offset(Odometry::kId, "frame_id"), 228);
  EXPECT_EQ(offset(Odometry::kId, "child_frame_id"), 229);
  EXPECT_EQ(offset(Odometry::kId, "estimator_type"), 231);
  EXPECT_EQ(offset(Odometry::kId, "quality"), 232);
  struct Lengths {
    uint32_t id;
    int base, max;
  };
  for (const Lengths& l : {Lengths{0, 9, 9},
                           {1, 31, 43},
                           {2, 12, 12},
                           {11, 6, 6},
                           {30, 28, 28},
                           {31, 32, 48},
                           {32, 28, 28},
                           {76, 33, 33},
                           {77, 3, 10},
                           {84, 53, 53},
                           {85, 51, 51},
                           {111, 16, 18},
                           {245, 2, 2},
                           {253, 51, 54},
                           {331, 230, 233}}) {
    const MessageInfo* info = FindMessage(l.id);
    ASSERT_NE(info, nullptr) << l.id;
    EXPECT_EQ(info->base_length, l.base) << info->name;
    EXPECT_EQ(info->max_length, l.max) << info->name;
  }
  EXPECT_EQ(Messages().size(), 15u);
  EXPECT_EQ(FindMessage(33), nullptr);  // GLOBAL_POSITION_INT: not in the codec
}

TEST(MavlinkCodec, CrcExtraOfEveryTableEqualsTheReference) {
  // Computed from the tables (message_table.h) and compared with the reference's values.
  EXPECT_EQ(ComputeCrcExtra<Heartbeat>(), 50);
  EXPECT_EQ(ComputeCrcExtra<SysStatus>(), 124);
  EXPECT_EQ(ComputeCrcExtra<SystemTime>(), 137);
  EXPECT_EQ(ComputeCrcExtra<SetMode>(), 89);
  EXPECT_EQ(ComputeCrcExtra<Attitude>(), 39);
  EXPECT_EQ(ComputeCrcExtra<AttitudeQuaternion>(), 246);
  EXPECT_EQ(ComputeCrcExtra<LocalPositionNed>(), 185);
  EXPECT_EQ(ComputeCrcExtra<CommandLong>(), 152);
  EXPECT_EQ(ComputeCrcExtra<CommandAck>(), 143);
  EXPECT_EQ(ComputeCrcExtra<SetPositionTargetLocalNed>(), 143);
  EXPECT_EQ(ComputeCrcExtra<PositionTargetLocalNed>(), 140);
  EXPECT_EQ(ComputeCrcExtra<Timesync>(), 34);
  EXPECT_EQ(ComputeCrcExtra<ExtendedSysState>(), 130);
  EXPECT_EQ(ComputeCrcExtra<StatusText>(), 83);
  EXPECT_EQ(ComputeCrcExtra<Odometry>(), 91);
}

TEST(MavlinkCodec, OdometryRoundTripsItsMocapFieldsAndExtensions) {
  Odometry o;
  o.time_usec = 12'345'678'901ull;
  o.frame_id = mav::kFrameLocalNed;
  o.child_frame_id = mav::kFrameBodyFrd;
  o.x = 1.5f;
  o.y = -2.25f;
  o.z = -1.5f;
  o.q = {0.5f, 0.5f, -0.5f, 0.5f};
  o.vx = 0.125f;
  o.yawspeed = -0.75f;
  o.pose_covariance[0] = std::numeric_limits<float>::quiet_NaN();
  o.velocity_covariance[20] = 3.0f;
  o.estimator_type = mav::kEstimatorTypeMocap;
  o.quality = -1;
  const Frame f = Encode(o, 7, 1, 1);
  EXPECT_EQ(f.size, 12 + 233);  // quality (-1) is the last byte: nothing to strip
  Parser parser;
  parser.Push(f.span());
  Packet p;
  ASSERT_TRUE(parser.Next(&p));
  const auto d = Decode<Odometry>(p);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->time_usec, o.time_usec);
  EXPECT_EQ(d->frame_id, 1);
  EXPECT_EQ(d->child_frame_id, 12);
  EXPECT_EQ(d->x, 1.5f);
  EXPECT_EQ(d->y, -2.25f);
  EXPECT_EQ(d->z, -1.5f);
  EXPECT_EQ(d->q, o.q);
  EXPECT_EQ(d->vx, 0.125f);
  EXPECT_EQ(d->yawspeed, -0.75f);
  EXPECT_TRUE(std::isnan(d->pose_covariance[0]));
  EXPECT_EQ(d->velocity_covariance[20], 3.0f);
  EXPECT_EQ(d->estimator_type, 6);
  EXPECT_EQ(d->quality, -1);
  EXPECT_EQ(d->reset_counter, 0);
}

TEST(MavlinkCodec, X25CrcOfTheCheckString) {
  // CRC-16/MCRF4XX's check value over "123456789".
  const std::string s = "123456789";
  EXPECT_EQ(Crc16(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(s.data()), s.size())),
            0x6F91);
}

template <class M>
void RoundTrip(std::mt19937_64& rng, int version) {
  if (version == 1 && M::kId > 255) return;  // v1 has one byte for the id (ODOMETRY: 331)
  Parser parser;
  for (int i = 0; i < 200; ++i) {
    const M m = RandomMessage<M>(rng);
    const Frame f = Encode(m, static_cast<uint8_t>(i), 7, 9, version);
    const auto packets = ParseAll(f.span(), &parser);
    ASSERT_EQ(packets.size(), 1u) << M::kName;
    EXPECT_EQ(packets[0].version, version);
    EXPECT_EQ(packets[0].seq, static_cast<uint8_t>(i));
    EXPECT_EQ(packets[0].sysid, 7);
    EXPECT_EQ(packets[0].compid, 9);
    const auto back = Decode<M>(packets[0]);
    ASSERT_TRUE(back);
    if (version == 2) {
      EXPECT_EQ(MessageText(*back), MessageText(m));
    } else {  // v1 carries the base fields only: extensions come back zero
      M base = m;
      std::size_t k = 0;
      ForEachField(base, [&](std::string_view, auto& v) {
        if (kXmlFields<M>[k++].extension) std::memset(&v, 0, sizeof(v));
      });
      EXPECT_EQ(MessageText(*back), MessageText(base));
    }
  }
  EXPECT_EQ(parser.stats().dropped(), 0u);
}

template <class... M>
void RoundTripAll(MessageList<M...>, int version) {
  std::mt19937_64 rng(42);
  (RoundTrip<M>(rng, version), ...);
}

TEST(MavlinkCodec, RoundTripsEveryMessageWithRandomFields) { RoundTripAll(AllMessages{}, 2); }

TEST(MavlinkCodec, DecodesVersion1Frames) { RoundTripAll(AllMessages{}, 1); }

TEST(MavlinkCodec, Version1FrameHasItsHeaderAndTheBaseLength) {
  CommandAck ack;
  ack.command = 400;
  ack.progress = 50;  // an extension: not in a v1 frame
  const Frame f = Encode(ack, 4, 1, 1, 1);
  ASSERT_EQ(f.size, 6 + 3 + 2);
  EXPECT_EQ(Hex(std::span<const uint8_t>(f.bytes.data(), 6)), "fe030401014d");
  uint16_t crc = Crc16(std::span<const uint8_t>(f.bytes.data() + 1, 5 + 3));
  crc = CrcAccumulate(CommandAck::kCrcExtra, crc);
  EXPECT_EQ(f.bytes[9] | f.bytes[10] << 8, crc);
}

TEST(MavlinkCodec, StripsTrailingZerosButKeepsOneByte) {
  EXPECT_EQ(Encode(ExtendedSysState{}, 0, 1, 1).bytes[1], 1);  // all zero: len 1, not 0
  ExtendedSysState s;
  s.vtol_state = 0;
  s.landed_state = 2;
  EXPECT_EQ(Encode(s, 0, 1, 1).bytes[1], 2);
  CommandLong c;
  c.target_component = 1;  // confirmation (the last byte) 0
  EXPECT_EQ(Encode(c, 0, 1, 1).bytes[1], 32);
  c.target_component = 0;
  c.target_system = 0;
  c.command = 0;
  c.param7 = 0;
  c.param1 = 1;  // 0x3f800000: the bytes 0, 0, 0x80, 0x3f
  EXPECT_EQ(Encode(c, 0, 1, 1).bytes[1], 4);
}

TEST(MavlinkCodec, DecodesAPayloadOfLengthZeroAsAllZero) {
  // node-mavlink sends an all-zero payload with len 0 (reference §1.2).
  Parser parser;
  const auto packets = ParseAll(Unhex("fd00000008ffbef500001b3e"), &parser);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0].len, 0);
  EXPECT_EQ(packets[0].msgid, ExtendedSysState::kId);
  EXPECT_EQ(MessageText(*Decode<ExtendedSysState>(packets[0])),
            "EXTENDED_SYS_STATE vtol_state=0 landed_state=0");
}

TEST(MavlinkCodec, MissingExtensionsReadAsZero) {
  // The reference's COMMAND_ACK (len 2) carries neither result nor the extensions.
  Parser parser;
  const auto packets = ParseAll(Unhex("fd0200000401014d000090014567"), &parser);
  ASSERT_EQ(packets.size(), 1u);
  const CommandAck ack = *Decode<CommandAck>(packets[0]);
  EXPECT_EQ(ack.command, 400);
  EXPECT_EQ(ack.result, 0);
  EXPECT_EQ(ack.progress, 0);
  EXPECT_EQ(ack.result_param2, 0);
  EXPECT_EQ(ack.target_component, 0);
}

TEST(MavlinkCodec, EncoderCountsItsSequenceAndWraps) {
  Encoder enc(1, 191);
  for (int i = 0; i < 300; ++i) {
    const Frame f = enc(Heartbeat{});
    EXPECT_EQ(f.bytes[4], static_cast<uint8_t>(i));
    EXPECT_EQ(f.bytes[5], 1);
    EXPECT_EQ(f.bytes[6], 191);
  }
}

TEST(MavlinkCodec, EncodingARealControllerSetpointKeepsNaN) {
  // PX4 takes an ignored field as NaN; a NaN must survive the wire.
  SetPositionTargetLocalNed sp;
  sp.x = std::nanf("");
  Parser parser;
  const auto packets = ParseAll(Encode(sp, 0, 1, 1).span(), &parser);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_TRUE(std::isnan(Decode<SetPositionTargetLocalNed>(packets[0])->x));
}

}  // namespace
}  // namespace airpilot::mavlink
