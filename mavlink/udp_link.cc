#include "mavlink/udp_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace airpilot::mavlink {
namespace {

std::string Errno() { return std::strerror(errno); }

sockaddr_in Resolve(const LinkUrl& url, const std::string& host) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(url.port);
  if (host.empty()) {
    addr.sin_addr.s_addr = htonl(INADDR_ANY);
    return addr;
  }
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) == 1) return addr;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw LinkError("link '" + url.text + "': cannot resolve host '" + host +
                    "': " + gai_strerror(rc));
  }
  addr.sin_addr = reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr;
  freeaddrinfo(found);
  return addr;
}

}  // namespace

UdpLink::UdpLink(const LinkUrl& url) : url_(url) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw LinkError("link '" + url.text + "': socket: " + Errno());
  try {
    if (url.kind == LinkUrl::Kind::kUdpIn) {
      const sockaddr_in addr = Resolve(url, url.host);
      if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
        throw LinkError("link '" + url.text + "': cannot listen on port " +
                        std::to_string(url.port) + ": " + Errno());
      }
    } else {
      partner_ = Resolve(url, url.host);
    }
  } catch (...) {
    close(fd_);
    throw;
  }
}

UdpLink::~UdpLink() { close(fd_); }

uint16_t UdpLink::local_port() const {
  sockaddr_in addr{};
  socklen_t n = sizeof(addr);
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &n) != 0) return 0;
  return ntohs(addr.sin_port);
}

uint16_t UdpLink::partner_port() const { return partner_ ? ntohs(partner_->sin_port) : 0; }

bool UdpLink::Send(std::span<const uint8_t> frame) {
  if (!partner_) {
    ++stats_.send_failures;
    return false;
  }
  const ssize_t n = sendto(fd_, frame.data(), frame.size(), 0,
                           reinterpret_cast<const sockaddr*>(&*partner_), sizeof(*partner_));
  if (n != static_cast<ssize_t>(frame.size())) {
    // EAGAIN (a full buffer) or ECONNREFUSED (nobody listens yet, reported by a later send):
    // a lost datagram, as UDP loses them; the caller's stream goes on.
    ++stats_.send_failures;
    return false;
  }
  ++stats_.frames_sent;
  stats_.bytes_sent += frame.size();
  return true;
}

void UdpLink::ReadDatagrams() {
  std::array<uint8_t, 65536> buf;
  // At most a batch per call, so that a flood cannot keep Receive from returning.
  for (int i = 0; i < 256; ++i) {
    sockaddr_in from{};
    socklen_t from_len = sizeof(from);
    const ssize_t n =
        recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) {
      if (errno == EINTR) continue;
      // EAGAIN: drained. ECONNREFUSED: an earlier send found no listener; not an input error.
      return;
    }
    if (url_.kind == LinkUrl::Kind::kUdpIn && !partner_) partner_ = from;
    ++stats_.datagrams;
    const uint64_t before = parser_.stats().packets;
    parser_.TakeFirstDrop();
    parser_.Push(std::span<const uint8_t>(buf.data(), static_cast<std::size_t>(n)));
    parser_.EndOfInput();
    Packet p;
    while (parser_.Next(&p)) ready_.push_back(p);
    const auto first = parser_.TakeFirstDrop();
    if (parser_.stats().packets == before) {
      ++stats_.datagrams_dropped;
      // An empty datagram holds no frame at all: garbage.
      ++stats_.datagram_drops[static_cast<int>(first.value_or(DropReason::kGarbage))];
    }
    stats_.parser = parser_.stats();
  }
}

bool UdpLink::Receive(Packet* out, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (ready_.empty()) ReadDatagrams();
    if (!ready_.empty()) {
      *out = ready_.front();
      ready_.pop_front();
      return true;
    }
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    const int rc = poll(&p, 1, static_cast<int>(left.count()));
    if (rc < 0 && errno != EINTR) throw LinkError("link '" + url_.text + "': poll: " + Errno());
    if (rc == 0) return false;
  }
}

}  // namespace airpilot::mavlink
