#include "mavlink/serial_link.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace airpilot::mavlink {
namespace {

struct Baud {
  int value;
  speed_t code;
};
constexpr Baud kBauds[] = {{9600, B9600},       {19200, B19200},     {38400, B38400},
                           {57600, B57600},     {115200, B115200},   {230400, B230400},
                           {460800, B460800},   {500000, B500000},   {576000, B576000},
                           {921600, B921600},   {1000000, B1000000}, {1500000, B1500000},
                           {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000}};

std::string Errno() { return std::strerror(errno); }

}  // namespace

bool IsSupportedBaud(int baud) {
  for (const Baud& b : kBauds) {
    if (b.value == baud) return true;
  }
  return false;
}

std::string SupportedBauds() {
  std::string out;
  for (const Baud& b : kBauds) {
    if (!out.empty()) out += ", ";
    out += std::to_string(b.value);
  }
  return out;
}

SerialLink::SerialLink(const LinkUrl& url) : url_(url) {
  fd_ = open(url.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw LinkError("link '" + url.text + "': cannot open " + url.device + ": " + Errno());
  termios t{};
  speed_t speed = B57600;
  for (const Baud& b : kBauds) {
    if (b.value == url.baud) speed = b.code;
  }
  if (tcgetattr(fd_, &t) != 0) {
    const std::string why = Errno();
    close(fd_);
    throw LinkError("link '" + url.text + "': " + url.device + " is not a tty: " + why);
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, speed) != 0 || cfsetospeed(&t, speed) != 0 ||
      tcsetattr(fd_, TCSANOW, &t) != 0) {
    const std::string why = Errno();
    close(fd_);
    throw LinkError("link '" + url.text + "': cannot set " + url.device + " to raw " +
                    std::to_string(url.baud) + " baud: " + why);
  }
  tcflush(fd_, TCIOFLUSH);
}

SerialLink::~SerialLink() { close(fd_); }

bool SerialLink::Send(std::span<const uint8_t> frame) {
  // A frame goes out whole or not at all, as far as the tty's buffer allows: a partial write's
  // rest is written with bounded waits, since a half frame would cost the far side a resync.
  std::size_t done = 0;
  int waits = 0;
  while (done < frame.size()) {
    const ssize_t n = write(fd_, frame.data() + done, frame.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN && done > 0 && waits++ < 10) {
      pollfd p{fd_, POLLOUT, 0};
      poll(&p, 1, 10);
      continue;
    }
    ++stats_.send_failures;
    return false;
  }
  ++stats_.frames_sent;
  stats_.bytes_sent += frame.size();
  return true;
}

bool SerialLink::Receive(Packet* out, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::array<uint8_t, 4096> buf;
  for (;;) {
    const bool got = parser_.Next(out);
    stats_.parser = parser_.stats();
    if (got) return true;
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd p{fd_, POLLIN, 0};
    const int rc = poll(&p, 1, static_cast<int>(std::max<int64_t>(left.count(), 0)));
    if (rc < 0 && errno != EINTR) throw LinkError("link '" + url_.text + "': poll: " + Errno());
    if (rc > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t n = read(fd_, buf.data(), buf.size());
      if (n > 0) {
        parser_.Push(std::span<const uint8_t>(buf.data(), static_cast<std::size_t>(n)));
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EINTR && errno != EIO) {
        throw LinkError("link '" + url_.text + "': read: " + Errno());
      }
      // EIO or 0: the other end (a pty's master, a USB device) is gone for now; wait it out.
      if (left.count() <= 0) return false;
      if (p.revents & (POLLHUP | POLLERR)) {
        poll(nullptr, 0, static_cast<int>(std::min<int64_t>(left.count(), 10)));
      }
      continue;
    }
    if (left.count() <= 0) return false;
  }
}

}  // namespace airpilot::mavlink
