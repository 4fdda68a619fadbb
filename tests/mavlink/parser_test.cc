#include "mavlink/parser.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "tests/mavlink/mavlink_test_support.h"

namespace airpilot::mavlink {
namespace {

using testing::MessageText;
using testing::RandomMessage;

std::vector<uint8_t> Bytes(const Frame& f) { return {f.bytes.begin(), f.bytes.begin() + f.size}; }

void Append(std::vector<uint8_t>* out, const std::vector<uint8_t>& more) {
  out->insert(out->end(), more.begin(), more.end());
}

std::vector<Packet> Drain(Parser* parser) {
  std::vector<Packet> out;
  Packet p;
  while (parser->Next(&p)) out.push_back(p);
  return out;
}

// A frame with a valid checksum for whatever header and payload it is given.
std::vector<uint8_t> RawV2(uint8_t len, uint8_t incompat, uint32_t msgid, uint8_t crc_extra,
                           const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> f = {kStxV2,
                            len,
                            incompat,
                            0,
                            0,
                            1,
                            1,
                            static_cast<uint8_t>(msgid),
                            static_cast<uint8_t>(msgid >> 8),
                            static_cast<uint8_t>(msgid >> 16)};
  Append(&f, payload);
  uint16_t crc = Crc16(std::span<const uint8_t>(f.data() + 1, f.size() - 1));
  crc = CrcAccumulate(crc_extra, crc);
  f.push_back(static_cast<uint8_t>(crc));
  f.push_back(static_cast<uint8_t>(crc >> 8));
  return f;
}

Heartbeat SomeHeartbeat(uint32_t mode) {
  Heartbeat hb;
  hb.type = mav::kTypeQuadrotor;
  hb.autopilot = mav::kAutopilotPx4;
  hb.custom_mode = mode;
  return hb;
}

TEST(MavlinkParser, ResynchronisesAfterGarbageWithFalseStartBytes) {
  std::vector<uint8_t> bytes = {0x00, 0xFD, 0x03, 0xFE, 0x12, 0xFD, 0xFD, 0x44};  // false starts
  Append(&bytes, Bytes(Encode(SomeHeartbeat(1), 0, 1, 1)));
  Append(&bytes, {0xFE, 0x05, 0x99});
  Append(&bytes, Bytes(Encode(SomeHeartbeat(2), 1, 1, 1)));
  Append(&bytes, Bytes(Encode(SomeHeartbeat(3), 2, 1, 1, 1)));  // a v1 frame among them
  Parser parser;
  parser.Push(bytes);
  parser.EndOfInput();
  const auto packets = Drain(&parser);
  ASSERT_EQ(packets.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(Decode<Heartbeat>(packets[i])->custom_mode, static_cast<uint32_t>(i + 1));
  }
  EXPECT_EQ(packets[2].version, 1);
  EXPECT_EQ(parser.stats().packets, 3u);
  EXPECT_GT(parser.stats().drop(DropReason::kBadCrc), 0u);
  EXPECT_GT(parser.stats().drop(DropReason::kGarbage), 0u);
  EXPECT_EQ(parser.stats().bytes, bytes.size());
}

TEST(MavlinkParser, ByteAtATimeGivesTheSamePackets) {
  std::mt19937_64 rng(7);
  std::vector<uint8_t> bytes;
  std::vector<std::string> sent;
  for (int i = 0; i < 50; ++i) {
    const auto m = RandomMessage<SetPositionTargetLocalNed>(rng);
    sent.push_back(MessageText(m));
    Append(&bytes, Bytes(Encode(m, static_cast<uint8_t>(i), 255, 190)));
    if (i % 5 == 0) Append(&bytes, {0xFD, 0x01});  // a torn frame's start between frames
  }
  Parser parser;
  std::vector<std::string> got;
  Packet p;
  for (uint8_t b : bytes) {
    parser.Push(std::span<const uint8_t>(&b, 1));
    while (parser.Next(&p)) got.push_back(MessageText(*Decode<SetPositionTargetLocalNed>(p)));
  }
  EXPECT_EQ(got, sent);
}

TEST(MavlinkParser, RejectsASignedPacketAndSkipsItsSignature) {
  const Frame hb = Encode(SomeHeartbeat(7), 0, 1, 1);
  std::vector<uint8_t> payload(hb.bytes.begin() + 10, hb.bytes.begin() + 10 + hb.bytes[1]);
  std::vector<uint8_t> bytes = RawV2(hb.bytes[1], kIncompatSigned, 0, 50, payload);
  // The 13 signature bytes, with start bytes in them that must not start a frame.
  Append(&bytes, {0x01, 0xFD, 0xFD, 0xFE, 0, 0, 0, 0xFD, 0, 0, 0, 0, 0});
  Append(&bytes, Bytes(Encode(SomeHeartbeat(8), 1, 1, 1)));
  Parser parser;
  parser.Push(bytes);
  const auto packets = Drain(&parser);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(Decode<Heartbeat>(packets[0])->custom_mode, 8u);
  EXPECT_EQ(parser.stats().drop(DropReason::kSigned), 1u);
  EXPECT_EQ(parser.stats().dropped(), 1u);
}

TEST(MavlinkParser, SkipsUnknownIdsWholeAndCountsThem) {
  // GLOBAL_POSITION_INT (33) as PX4 sends it: not in the codec. Its payload holds a start byte.
  std::vector<uint8_t> global(28, 0);
  global[5] = 0xFD;
  global[6] = 0x05;
  std::vector<uint8_t> bytes = RawV2(28, 0, 33, 104, global);
  Append(&bytes, Bytes(Encode(SomeHeartbeat(9), 1, 1, 1)));
  Parser parser;
  parser.Push(bytes);
  const auto packets = Drain(&parser);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(parser.stats().drop(DropReason::kUnknownId), 1u);
  EXPECT_EQ(parser.stats().dropped(), 1u);
  EXPECT_EQ(parser.stats().garbage_bytes, 0u);
}

TEST(MavlinkParser, AnUnknownFrameInAStreamIsSkippedOnceTheNextFrameStarts) {
  std::vector<uint8_t> unknown = RawV2(4, 0, 33, 104, {0xFD, 0x10, 0x00, 0x01});
  Parser parser;
  parser.Push(unknown);
  EXPECT_TRUE(Drain(&parser).empty());  // where it ends is not known yet
  EXPECT_EQ(parser.stats().dropped(), 0u);
  parser.Push(Bytes(Encode(SomeHeartbeat(4), 0, 1, 1)));
  const auto packets = Drain(&parser);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(Decode<Heartbeat>(packets[0])->custom_mode, 4u);
  EXPECT_EQ(parser.stats().drop(DropReason::kUnknownId), 1u);
  EXPECT_EQ(parser.stats().dropped(), 1u);
}

TEST(MavlinkParser, CountsEachDropByItsReason) {
  std::vector<uint8_t> bytes;
  Frame bad = Encode(SomeHeartbeat(1), 0, 1, 1);
  bad.bytes[12] ^= 0x40;  // a payload bit: bad CRC
  Append(&bytes, Bytes(bad));
  // EXTENDED_SYS_STATE with 5 bytes (the message has 2), checksum right: bad length.
  Append(&bytes, RawV2(5, 0, ExtendedSysState::kId, 130, {1, 2, 3, 4, 5}));
  // An incompat flag we do not know (0x02): dropped as MAVLink says.
  Append(&bytes, RawV2(2, 0x02, ExtendedSysState::kId, 130, {1, 2}));
  // A v1 frame shorter than the message's base fields.
  {
    std::vector<uint8_t> v1 = {kStxV1, 2, 0, 1, 1, 0, 0xAA, 0xBB};
    uint16_t crc = Crc16(std::span<const uint8_t>(v1.data() + 1, v1.size() - 1));
    crc = CrcAccumulate(Heartbeat::kCrcExtra, crc);
    v1.push_back(static_cast<uint8_t>(crc));
    v1.push_back(static_cast<uint8_t>(crc >> 8));
    Append(&bytes, v1);
  }
  Append(&bytes, Bytes(Encode(SomeHeartbeat(2), 1, 1, 1)));
  Parser parser;
  parser.Push(bytes);
  const auto packets = Drain(&parser);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(Decode<Heartbeat>(packets[0])->custom_mode, 2u);
  const ParserStats& s = parser.stats();
  EXPECT_GE(s.drop(DropReason::kBadCrc), 1u);
  EXPECT_EQ(s.drop(DropReason::kBadLength), 2u);
  EXPECT_EQ(s.drop(DropReason::kIncompatFlags), 1u);
  EXPECT_EQ(s.drop(DropReason::kSigned), 0u);
}

TEST(MavlinkParser, EndOfInputDropsATornFrameAndFindsTheFramesAfterAFalseStart) {
  Parser parser;
  // A false start that claims 200 bytes, then a real frame, then the datagram ends.
  std::vector<uint8_t> bytes = {0xFD, 200, 0, 0, 0, 1, 1, 0, 0, 0};
  Append(&bytes, Bytes(Encode(SomeHeartbeat(5), 0, 1, 1)));
  parser.Push(bytes);
  EXPECT_TRUE(Drain(&parser).empty());  // a stream would wait for the 200 bytes
  parser.EndOfInput();
  const auto packets = Drain(&parser);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(parser.stats().drop(DropReason::kTruncated), 1u);
  EXPECT_EQ(parser.TakeFirstDrop(), DropReason::kTruncated);
  EXPECT_EQ(parser.TakeFirstDrop(), std::nullopt);

  // A frame cut short: truncated; the next input starts afresh.
  const Frame hb = Encode(SomeHeartbeat(6), 1, 1, 1);
  parser.Push(std::span<const uint8_t>(hb.bytes.data(), hb.size - 3));
  parser.EndOfInput();
  EXPECT_TRUE(Drain(&parser).empty());
  EXPECT_EQ(parser.TakeFirstDrop(), DropReason::kTruncated);
  parser.Push(hb.span());
  parser.EndOfInput();
  EXPECT_EQ(Drain(&parser).size(), 1u);
  EXPECT_EQ(parser.TakeFirstDrop(), std::nullopt);
}

TEST(MavlinkParser, GarbageRunsAreCountedOncePerRun) {
  Parser parser;
  const std::vector<uint8_t> junk = {1, 2, 3, 4, 5};
  parser.Push(junk);
  parser.EndOfInput();
  EXPECT_TRUE(Drain(&parser).empty());
  EXPECT_EQ(parser.stats().drop(DropReason::kGarbage), 1u);
  EXPECT_EQ(parser.stats().garbage_bytes, 5u);
  EXPECT_EQ(parser.TakeFirstDrop(), DropReason::kGarbage);
}

TEST(MavlinkParser, RandomAndBitFlippedInputNeverCrashesAndDeliversOnlyCheckedFrames) {
  std::mt19937_64 rng(123);
  Parser parser;
  uint64_t sent_ok = 0;
  for (int i = 0; i < 10000; ++i) {
    std::vector<uint8_t> bytes;
    if (i % 2 == 0) {  // random bytes of random length, start bytes likely
      bytes.resize(rng() % 300);
      for (uint8_t& b : bytes) b = rng() % 4 == 0 ? (rng() % 2 ? kStxV2 : kStxV1) : rng();
    } else {  // a valid frame with one bit flipped
      const auto m = RandomMessage<SetPositionTargetLocalNed>(rng);
      bytes = Bytes(Encode(m, 0, 255, 190));
      bytes[rng() % bytes.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
    }
    parser.Push(bytes);
    parser.EndOfInput();
    Packet p;
    while (parser.Next(&p)) {
      // Whatever comes through is a frame whose checksum held: it decodes within bounds.
      ASSERT_LE(p.len, FindMessage(p.msgid)->max_length);
      ++sent_ok;
    }
  }
  EXPECT_EQ(parser.stats().packets, sent_ok);
  EXPECT_GT(parser.stats().drop(DropReason::kBadCrc), 4000u);  // nearly every flipped frame
  EXPECT_GT(parser.stats().drop(DropReason::kGarbage), 1000u);
}

}  // namespace
}  // namespace airpilot::mavlink
