// UDP links (link.h): datagrams -> Parser, one datagram at a time, so that a frame never spans
// two datagrams and every datagram that yields nothing is counted with its reason.
#pragma once

#include <netinet/in.h>

#include <deque>
#include <optional>

#include "mavlink/link.h"

namespace airpilot::mavlink {

class UdpLink : public Link {
 public:
  explicit UdpLink(const LinkUrl& url);  // throws LinkError
  ~UdpLink() override;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  bool Send(std::span<const uint8_t> frame) override;
  bool Receive(Packet* out, std::chrono::milliseconds timeout) override;
  const LinkStats& stats() const override { return stats_; }
  const LinkUrl& url() const override { return url_; }

  uint16_t local_port() const;  // the bound port (udpin with port 0: the one the system chose)
  bool has_partner() const { return partner_.has_value(); }
  // The partner's port, 0 before one latched.
  uint16_t partner_port() const;

 private:
  void ReadDatagrams();

  LinkUrl url_;
  int fd_ = -1;
  std::optional<sockaddr_in> partner_;  // udp: the target; udpin: the first sender
  Parser parser_;
  std::deque<Packet> ready_;
  LinkStats stats_;
};

}  // namespace airpilot::mavlink
