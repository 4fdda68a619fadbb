// A serial link (link.h): a tty in raw mode (termios: 8N1, no flow control, no echo, no line
// discipline) -> Parser as a byte stream, so a frame may arrive in pieces.
#pragma once

#include <string>

#include "mavlink/link.h"

namespace airpilot::mavlink {

bool IsSupportedBaud(int baud);
std::string SupportedBauds();  // "9600, 19200, ...", for error messages

class SerialLink : public Link {
 public:
  explicit SerialLink(const LinkUrl& url);  // throws LinkError
  ~SerialLink() override;
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;

  bool Send(std::span<const uint8_t> frame) override;
  bool Receive(Packet* out, std::chrono::milliseconds timeout) override;
  const LinkStats& stats() const override { return stats_; }
  const LinkUrl& url() const override { return url_; }

 private:
  LinkUrl url_;
  int fd_ = -1;
  Parser parser_;
  LinkStats stats_;
};

}  // namespace airpilot::mavlink
