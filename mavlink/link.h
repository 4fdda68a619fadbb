// Links: a URL -> ParseLinkUrl -> OpenLink -> Send (frames out) / Receive (packets in, waiting
// at most a given time). Non-blocking descriptors and poll(2) with a timeout: no call blocks
// longer than asked.
//   udp://HOST:PORT        send to HOST:PORT from an ephemeral port; accept what comes back
//   udpin://[HOST]:PORT    listen on PORT (all interfaces without HOST) and reply to the first
//                          sender, latched as PX4 latches its partner (port 0: any free port)
//   serial:///dev/PATH:BAUD  a tty in raw mode (termios) at one of the standard bauds
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "mavlink/codec.h"
#include "mavlink/parser.h"

namespace airpilot::mavlink {

// A URL that is not one of the forms above; what() names the URL. A caller's bad input.
class LinkUrlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// A link that cannot be opened (no such device, port in use) or fails while in use.
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LinkUrl {
  enum class Kind { kUdpOut, kUdpIn, kSerial };
  Kind kind = Kind::kUdpOut;
  std::string text;  // as given
  std::string host;  // udp: the target; udpin: the address to bind ("" = any)
  uint16_t port = 0;
  std::string device;  // serial
  int baud = 0;
};
// Throws LinkUrlError.
LinkUrl ParseLinkUrl(const std::string& url);

struct LinkStats {
  ParserStats parser;
  uint64_t datagrams = 0;          // udp: received
  uint64_t datagrams_dropped = 0;  // udp: received, but gave no packet
  // Why: the first drop in each such datagram, by reason.
  std::array<uint64_t, static_cast<int>(DropReason::kCount)> datagram_drops{};
  uint64_t frames_sent = 0;
  uint64_t bytes_sent = 0;
  uint64_t send_failures = 0;  // no partner yet, a full buffer, an error
};

class Link {
 public:
  virtual ~Link() = default;
  // Sends one frame. False when it was not sent (udpin before a partner latched, a full
  // socket or tty buffer); counted in stats().send_failures.
  virtual bool Send(std::span<const uint8_t> frame) = 0;
  // The next packet, waiting at most timeout for it; false when none came.
  virtual bool Receive(Packet* out, std::chrono::milliseconds timeout) = 0;
  virtual const LinkStats& stats() const = 0;
  virtual const LinkUrl& url() const = 0;
};

// Throws LinkError when the link cannot be opened, naming the URL and the system's reason.
std::unique_ptr<Link> OpenLink(const LinkUrl& url);
std::unique_ptr<Link> OpenLink(const std::string& url);

}  // namespace airpilot::mavlink
