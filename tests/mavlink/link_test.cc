#include "mavlink/link.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "mavlink/serial_link.h"
#include "mavlink/udp_link.h"
#include "tests/mavlink/mavlink_test_support.h"

namespace airpilot::mavlink {
namespace {

using namespace std::chrono_literals;
using testing::RandomMessage;

// Generous: a loopback datagram arrives in microseconds; the bound only keeps a broken link
// from hanging the test.
constexpr auto kWait = 5000ms;

std::string UrlError(const std::string& url) {
  try {
    ParseLinkUrl(url);
  } catch (const LinkUrlError& e) {
    return e.what();
  }
  return "";
}

TEST(MavlinkLinkUrl, ParsesTheThreeForms) {
  LinkUrl u = ParseLinkUrl("udp://127.0.0.1:14580");
  EXPECT_EQ(u.kind, LinkUrl::Kind::kUdpOut);
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_EQ(u.port, 14580);
  u = ParseLinkUrl("udpin://:14540");
  EXPECT_EQ(u.kind, LinkUrl::Kind::kUdpIn);
  EXPECT_EQ(u.host, "");
  EXPECT_EQ(u.port, 14540);
  u = ParseLinkUrl("udpin://127.0.0.1:0");
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_EQ(u.port, 0);
  u = ParseLinkUrl("serial:///dev/ttyACM0:921600");
  EXPECT_EQ(u.kind, LinkUrl::Kind::kSerial);
  EXPECT_EQ(u.device, "/dev/ttyACM0");
  EXPECT_EQ(u.baud, 921600);
}

TEST(MavlinkLinkUrl, RejectsBadUrlsNamingThem) {
  for (const std::string url :
       {"tcp://127.0.0.1:5760", "udp://127.0.0.1", "udp://:14540", "udp://127.0.0.1:0",
        "udp://127.0.0.1:70000", "udp://127.0.0.1:14x", "udpin://:-1", "serial:///dev/ttyS0",
        "serial:///dev/ttyS0:12345", "serial:///dev/ttyS0:fast", "serial://ttyS0:57600",
        "/dev/ttyACM0", ""}) {
    const std::string e = UrlError(url);
    EXPECT_NE(e.find("link URL '" + url + "'"), std::string::npos) << url << ": " << e;
  }
  EXPECT_NE(UrlError("tcp://h:1").find("unknown scheme 'tcp'"), std::string::npos);
  EXPECT_NE(UrlError("udp://h:0").find("bad port '0'"), std::string::npos);
  EXPECT_NE(UrlError("serial:///dev/ttyS0:12345").find("bad baud '12345'"), std::string::npos);
  EXPECT_NE(UrlError("serial:///dev/ttyS0:12345").find("921600"), std::string::npos);
}

TEST(MavlinkUdpLink, OpensNothingForADeviceThatIsNotThere) {
  try {
    OpenLink("serial:///dev/airpilot-no-such-tty:57600");
    FAIL() << "opened";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("serial:///dev/airpilot-no-such-tty:57600"),
              std::string::npos);
  }
}

TEST(MavlinkUdpLink, SendsAndReceivesOverLoopbackAndLatchesTheFirstSender) {
  UdpLink listener(ParseLinkUrl("udpin://127.0.0.1:0"));
  const std::string to = "udp://127.0.0.1:" + std::to_string(listener.local_port());
  UdpLink a(ParseLinkUrl(to));
  UdpLink b(ParseLinkUrl(to));

  // Before anyone spoke, the listener has nobody to send to.
  EXPECT_FALSE(listener.has_partner());
  EXPECT_FALSE(listener.Send(Encode(Heartbeat{}, 0, 1, 1).span()));
  EXPECT_EQ(listener.stats().send_failures, 1u);
  Packet p;
  EXPECT_FALSE(listener.Receive(&p, 0ms));

  Encoder ea(255, 190), eb(254, 1), el(1, 1);
  Heartbeat hb;
  hb.type = mav::kTypeGcs;
  ASSERT_TRUE(a.Send(ea(hb).span()));
  ASSERT_TRUE(listener.Receive(&p, kWait));
  EXPECT_EQ(p.sysid, 255);
  EXPECT_TRUE(listener.has_partner());
  EXPECT_EQ(listener.partner_port(), a.local_port());

  // A second sender is heard, but the partner stays the first (as PX4 latches).
  ASSERT_TRUE(b.Send(eb(hb).span()));
  ASSERT_TRUE(listener.Receive(&p, kWait));
  EXPECT_EQ(p.sysid, 254);
  EXPECT_EQ(listener.partner_port(), a.local_port());

  ExtendedSysState s;
  s.landed_state = 2;
  ASSERT_TRUE(listener.Send(el(s).span()));
  ASSERT_TRUE(a.Receive(&p, kWait));
  EXPECT_EQ(Decode<ExtendedSysState>(p)->landed_state, 2);
  EXPECT_FALSE(b.Receive(&p, 50ms));  // nothing went to the second sender
  EXPECT_EQ(listener.stats().datagrams, 2u);
  EXPECT_EQ(listener.stats().parser.packets, 2u);
  EXPECT_EQ(a.stats().frames_sent, 1u);
}

TEST(MavlinkUdpLink, ReceiveWaitsNoLongerThanAsked) {
  UdpLink listener(ParseLinkUrl("udpin://127.0.0.1:0"));
  Packet p;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(listener.Receive(&p, 20ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 20ms);  // it did wait, then gave up
}

TEST(MavlinkUdpLink, AListenPortInUseIsALinkErrorNamingTheUrl) {
  UdpLink first(ParseLinkUrl("udpin://127.0.0.1:0"));
  const std::string url = "udpin://127.0.0.1:" + std::to_string(first.local_port());
  try {
    OpenLink(url);
    FAIL() << "bound twice";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find(url), std::string::npos) << e.what();
  }
}

// 10,000 hostile datagrams at a listening endpoint, with a valid one after every hundred (which
// the listener answers, so the sender never outruns the socket's buffer): none crashes it, every
// bad one is counted as a dropped datagram with a reason, every good one comes through.
TEST(MavlinkUdpLink, TenThousandRandomAndBitFlippedDatagramsAreEachCountedAsDropped) {
  UdpLink listener(ParseLinkUrl("udpin://127.0.0.1:0"));
  UdpLink sender(ParseLinkUrl("udp://127.0.0.1:" + std::to_string(listener.local_port())));
  std::mt19937_64 rng(2024);
  Encoder enc(255, 190);
  int bad = 0, good = 0, received = 0;
  std::array<int, static_cast<int>(DropReason::kCount)> expected_at_least{};
  Packet p;
  while (bad < 10000) {
    std::vector<uint8_t> d;
    switch (bad % 4) {
      case 0:  // random bytes (an empty datagram too)
        d.resize(rng() % 100);
        for (uint8_t& b : d) b = static_cast<uint8_t>(rng());
        break;
      case 1: {  // a payload or checksum bit flipped: bad CRC
        const Frame f = enc(RandomMessage<SetPositionTargetLocalNed>(rng));
        d.assign(f.bytes.begin(), f.bytes.begin() + f.size);
        d[10 + rng() % (f.size - 10)] ^= static_cast<uint8_t>(1u << (rng() % 8));
        for (std::size_t i = 1; i < d.size(); ++i) {
          if (d[i] == kStxV2 || d[i] == kStxV1) d[i] = 0x55;  // one candidate frame only
        }
        ++expected_at_least[static_cast<int>(DropReason::kBadCrc)];
        break;
      }
      case 2: {  // the signed flag set (and the CRC fixed up): signed, not supported
        const Frame f = enc(RandomMessage<Attitude>(rng));
        d.assign(f.bytes.begin(), f.bytes.begin() + f.size - 2);
        d[2] = kIncompatSigned;
        uint16_t crc = Crc16(std::span<const uint8_t>(d.data() + 1, d.size() - 1));
        crc = CrcAccumulate(Attitude::kCrcExtra, crc);
        d.push_back(static_cast<uint8_t>(crc));
        d.push_back(static_cast<uint8_t>(crc >> 8));
        d.resize(d.size() + kSignatureLength, 0);
        ++expected_at_least[static_cast<int>(DropReason::kSigned)];
        break;
      }
      case 3: {  // cut short at any byte: truncated
        const Frame f = enc(RandomMessage<LocalPositionNed>(rng));
        d.assign(f.bytes.begin(), f.bytes.begin() + 1 + rng() % (f.size - 1));
        ++expected_at_least[static_cast<int>(DropReason::kTruncated)];
        break;
      }
    }
    ASSERT_TRUE(sender.Send(d));
    ++bad;
    if (bad % 100 == 0) {
      Heartbeat hb;
      hb.custom_mode = static_cast<uint32_t>(bad);
      ASSERT_TRUE(sender.Send(enc(hb).span()));
      ++good;
      // The listener reads until the heartbeat, then answers it.
      bool seen = false;
      while (!seen && listener.Receive(&p, kWait)) {
        ++received;
        if (auto h = Decode<Heartbeat>(p)) seen = h->custom_mode == static_cast<uint32_t>(bad);
      }
      ASSERT_TRUE(seen) << bad;
      ASSERT_TRUE(listener.Send(enc(Heartbeat{}).span()));
      ASSERT_TRUE(sender.Receive(&p, kWait));
    }
  }
  const LinkStats& s = listener.stats();
  EXPECT_EQ(s.datagrams, static_cast<uint64_t>(bad + good));
  EXPECT_EQ(s.datagrams_dropped, static_cast<uint64_t>(bad) - (received - good));
  uint64_t by_reason = 0;
  for (uint64_t n : s.datagram_drops) by_reason += n;
  EXPECT_EQ(by_reason, s.datagrams_dropped);
  for (int r = 0; r < static_cast<int>(DropReason::kCount); ++r) {
    EXPECT_GE(s.datagram_drops[r], static_cast<uint64_t>(expected_at_least[r]) * 99 / 100)
        << DropReasonName(static_cast<DropReason>(r));
  }
  // A random datagram holds a checksum-valid frame about never: all 10,000 are dropped.
  EXPECT_EQ(received, good);
}

// A pty pair stands in for the Pixhawk's USB serial: the link on the slave side, the test on
// the master side.
class Pty {
 public:
  Pty() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) return;
    name_ = ptsname(master_);
  }
  ~Pty() {
    if (master_ >= 0) close(master_);
  }
  int master() const { return master_; }
  const std::string& slave() const { return name_; }

 private:
  int master_ = -1;
  std::string name_;
};

TEST(MavlinkSerialLink, SendsAndReceivesOverAPtyInPieces) {
  Pty pty;
  ASSERT_FALSE(pty.slave().empty());
  auto link = OpenLink("serial://" + pty.slave() + ":921600");
  std::mt19937_64 rng(5);
  std::vector<uint8_t> stream = {0x00, 0xFD, 0x01};  // line noise before the first frame
  std::vector<std::string> sent;
  Encoder enc(1, 1);
  for (int i = 0; i < 20; ++i) {
    const auto m = RandomMessage<LocalPositionNed>(rng);
    sent.push_back(testing::MessageText(m));
    const Frame f = enc(m);
    stream.insert(stream.end(), f.bytes.begin(), f.bytes.begin() + f.size);
  }
  // Written in pieces of 7 bytes: frames arrive torn, as over a UART.
  std::vector<std::string> got;
  Packet p;
  for (std::size_t i = 0; i < stream.size(); i += 7) {
    const std::size_t n = std::min<std::size_t>(7, stream.size() - i);
    ASSERT_EQ(write(pty.master(), stream.data() + i, n), static_cast<ssize_t>(n));
    while (link->Receive(&p, 0ms))
      got.push_back(testing::MessageText(*Decode<LocalPositionNed>(p)));
  }
  while (got.size() < sent.size() && link->Receive(&p, kWait)) {
    got.push_back(testing::MessageText(*Decode<LocalPositionNed>(p)));
  }
  EXPECT_EQ(got, sent);

  // And the other way: what the link sends, the master reads, frame for frame.
  CommandAck ack;
  ack.command = mav::kCmdComponentArmDisarm;
  ack.result = mav::kResultTemporarilyRejected;
  const Frame f = Encode(ack, 9, 1, 1);
  ASSERT_TRUE(link->Send(f.span()));
  std::vector<uint8_t> back(f.size);
  std::size_t have = 0;
  while (have < back.size()) {
    pollfd pfd{pty.master(), POLLIN, 0};
    ASSERT_GT(poll(&pfd, 1, 5000), 0);
    const ssize_t n = read(pty.master(), back.data() + have, back.size() - have);
    ASSERT_GT(n, 0);
    have += static_cast<std::size_t>(n);
  }
  EXPECT_EQ(testing::Hex(back), testing::Hex(f.span()));  // raw: no CR/LF translation
}

}  // namespace
}  // namespace airpilot::mavlink
