// The codec's side of the node-mavlink check (tests/mavlink/node/check_codec.js drives it):
//   mavlink_codec_tool table          every message's table: id, CRC_EXTRA, lengths, fields
//   mavlink_codec_tool emit SEED N    N random instances of every message, one per line:
//                                     "HEX NAME field=value ..."
//                                     (tests/mavlink/mavlink_test_support.h)
//   mavlink_codec_tool decode         per hex frame on stdin, the packets our parser finds in it:
//                                     "_v=2 _seq=.. _sysid=.. _compid=.. NAME field=value ..."
//                                     or "drop REASON"
//   mavlink_codec_tool listen         udpin://127.0.0.1:0: prints "port N", answers each TIMESYNC
//                                     request (tc1 = 0) with tc1 = 1 and its ts1, and on a
//                                     STATUSTEXT "end" prints the link's counts as "name=value ..."
//                                     and exits
//   mavlink_codec_tool vehicle        Px4Endpoint on udpin://127.0.0.1:0 in real time, ticking
//                                     at 250 Hz, a vehicle standing still in the air: prints
//                                     "port N", then "failsafe after S" (vehicle time from the
//                                     last setpoint) when it enters the failsafe; STATUSTEXT
//                                     "end" ends it (check_endpoint.js drives it). Faults for
//                                     `airpilot fly`'s tests (tests/mavlink/fly/):
//                                       refuse-offboard: DO_SET_MODE OFFBOARD gets DENIED
//                                       heartbeats-for=S: no HEARTBEAT after S s
//                                       telemetry-for=S: no LOCAL_POSITION_NED, ATTITUDE or
//                                         ATTITUDE_QUATERNION after S s
// Exit 0, or 1 with a message on stderr.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mavlink/codec.h"
#include "mavlink/parser.h"
#include "mavlink/px4_endpoint.h"
#include "mavlink/udp_link.h"
#include "tests/mavlink/mavlink_test_support.h"

namespace airpilot::mavlink {
namespace {

int Table() {
  for (const MessageInfo& m : Messages()) {
    std::cout << m.name << " id=" << m.id << " crc_extra=" << int{m.crc_extra}
              << " base=" << m.base_length << " max=" << m.max_length;
    for (const FieldInfo& f : m.fields) {
      std::cout << " " << f.name << ":" << TypeName(f.type) << (f.array_length ? "[]" : "") << ":"
                << f.array_length << ":" << f.offset << ":" << (f.extension ? "ext" : "base");
    }
    std::cout << "\n";
  }
  return 0;
}

template <class... M>
void EmitAll(std::mt19937_64& rng, int n, MessageList<M...>) {
  Encoder enc(1, 1);
  auto one = [&]<class T>() {
    for (int i = 0; i < n; ++i) {
      const T m = testing::RandomMessage<T>(rng);
      std::cout << testing::Hex(enc(m).span()) << " " << testing::MessageText(m) << "\n";
    }
  };
  (one.template operator()<M>(), ...);
}

int Decode() {
  std::string line;
  Parser parser;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    parser.Push(testing::Unhex(line));
    parser.EndOfInput();
    Packet p;
    bool any = false;
    while (parser.Next(&p)) {
      any = true;
      std::cout << "_v=" << p.version << " _seq=" << int{p.seq} << " _sysid=" << int{p.sysid}
                << " _compid=" << int{p.compid} << " _len=" << int{p.len} << " ";
      const bool known = VisitMessageType(
          p.msgid, [&]<class M>() { std::cout << testing::MessageText(*mavlink::Decode<M>(p)); });
      if (!known) std::cout << "?";
      std::cout << (parser.TakeFirstDrop() ? " (after a drop)" : "") << "\n";
    }
    if (!any) {
      const auto why = parser.TakeFirstDrop();
      std::cout << "drop " << DropReasonName(why.value_or(DropReason::kGarbage)) << "\n";
    }
  }
  return 0;
}

int Listen() {
  UdpLink link(ParseLinkUrl("udpin://127.0.0.1:0"));
  std::cout << "port " << link.local_port() << std::endl;
  Encoder enc(1, 1);
  Packet p;
  for (;;) {
    if (!link.Receive(&p, std::chrono::seconds(60))) {
      std::cerr << "mavlink_codec_tool listen: nothing for 60 s\n";
      return 1;
    }
    if (auto t = mavlink::Decode<Timesync>(p); t && t->tc1 == 0) {
      Timesync reply;
      reply.tc1 = 1;
      reply.ts1 = t->ts1;
      link.Send(enc(reply).span());
    } else if (auto s = mavlink::Decode<StatusText>(p);
               s && std::string(s->text.data(), strnlen(s->text.data(), s->text.size())) == "end") {
      const LinkStats& st = link.stats();
      std::cout << "datagrams=" << st.datagrams << " datagrams_dropped=" << st.datagrams_dropped
                << " packets=" << st.parser.packets;
      for (int r = 0; r < static_cast<int>(DropReason::kCount); ++r) {
        std::cout << " datagram_" << DropReasonName(static_cast<DropReason>(r)) << "="
                  << st.datagram_drops[r];
      }
      for (int r = 0; r < static_cast<int>(DropReason::kCount); ++r) {
        std::cout << " frame_" << DropReasonName(static_cast<DropReason>(r)) << "="
                  << st.parser.drops[r];
      }
      std::cout << std::endl;
      return 0;
    }
  }
}

int Vehicle(int argc, char** argv) {
  bool refuse_offboard = false;
  double heartbeats_for = 1e300, telemetry_for = 1e300;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "refuse-offboard") {
      refuse_offboard = true;
    } else if (a.rfind("heartbeats-for=", 0) == 0) {
      heartbeats_for = std::stod(a.substr(15));
    } else if (a.rfind("telemetry-for=", 0) == 0) {
      telemetry_for = std::stod(a.substr(14));
    } else {
      throw std::runtime_error("vehicle: unknown fault '" + a + "'");
    }
  }
  // Whether a frame of ours goes out under the faults.
  auto passes = [&](const Frame& f, double t) {
    const uint32_t id = f.bytes[7] | f.bytes[8] << 8 | f.bytes[9] << 16;
    if (id == Heartbeat::kId) return t < heartbeats_for;
    if (id == LocalPositionNed::kId || id == Attitude::kId || id == AttitudeQuaternion::kId) {
      return t < telemetry_for;
    }
    return true;
  };
  UdpLink link(ParseLinkUrl("udpin://127.0.0.1:0"));
  std::cout << "port " << link.local_port() << std::endl;
  Px4Endpoint vehicle{Px4Endpoint::Params{}};
  VehicleTelemetry still;
  still.landed = false;
  still.position_ned = {0, 0, -1};
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double next_tick = 0, last_setpoint = 0, idle_since = 0;
  bool was_failsafe = false;
  std::vector<Frame> out;
  Packet p;
  for (;;) {
    const auto wait = std::chrono::milliseconds(
        std::max<int64_t>(0, static_cast<int64_t>((next_tick - now()) * 1000)));
    if (link.Receive(&p, wait)) {
      idle_since = now();
      if (auto s = mavlink::Decode<StatusText>(p);
          s && std::string(s->text.data(), strnlen(s->text.data(), s->text.size())) == "end") {
        return 0;
      }
      if (p.msgid == SetPositionTargetLocalNed::kId) last_setpoint = now();
      const auto c = mavlink::Decode<CommandLong>(p);
      if (refuse_offboard && c && c->command == mav::kCmdDoSetMode &&
          c->param2 == mav::kPx4MainOffboard) {
        CommandAck ack;
        ack.command = c->command;
        ack.result = mav::kResultDenied;
        ack.target_system = p.sysid;
        ack.target_component = p.compid;
        vehicle.Reply(ack, &out);
      } else {
        vehicle.Handle(p, now(), &out);
      }
    }
    if (now() >= next_tick) {
      vehicle.Tick(now(), still, &out);
      next_tick += 0.004;
      if (vehicle.in_failsafe() && !was_failsafe) {
        std::cout << "failsafe after " << now() - last_setpoint << std::endl;
      }
      was_failsafe = vehicle.in_failsafe();
    }
    for (const Frame& f : out) {
      if (passes(f, now())) link.Send(f.span());
    }
    out.clear();
    if (now() - idle_since > 60) {
      std::cerr << "mavlink_codec_tool vehicle: nothing for 60 s\n";
      return 1;
    }
  }
}

}  // namespace
}  // namespace airpilot::mavlink

int main(int argc, char** argv) {
  using namespace airpilot::mavlink;
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "table") return Table();
    if (mode == "emit" && argc == 4) {
      std::mt19937_64 rng(std::stoull(argv[2]));
      EmitAll(rng, std::stoi(argv[3]), AllMessages{});
      return 0;
    }
    if (mode == "decode") return Decode();
    if (mode == "listen") return Listen();
    if (mode == "vehicle") return Vehicle(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "mavlink_codec_tool: " << e.what() << "\n";
    return 1;
  }
  std::cerr
      << "usage: mavlink_codec_tool table | emit SEED N | decode | listen | vehicle [FAULT...]\n";
  return 1;
}
