#include "mavlink/link.h"

#include <charconv>

#include "mavlink/serial_link.h"
#include "mavlink/udp_link.h"

namespace airpilot::mavlink {
namespace {

constexpr const char* kForms =
    "expected udp://HOST:PORT, udpin://[HOST]:PORT or serial:///dev/PATH:BAUD";

[[noreturn]] void Fail(const std::string& url, const std::string& why) {
  throw LinkUrlError("link URL '" + url + "': " + why);
}

// "HOST:PORT" -> host, port; the host may be empty only when allowed.
void SplitHostPort(const std::string& url, const std::string& rest, bool host_optional,
                   bool port_zero_ok, LinkUrl* out) {
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos) Fail(url, "no port (" + std::string(kForms) + ")");
  out->host = rest.substr(0, colon);
  if (out->host.empty() && !host_optional) Fail(url, "no host (udp://HOST:PORT)");
  const std::string port = rest.substr(colon + 1);
  unsigned value = 0;
  auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535 ||
      (value == 0 && !port_zero_ok)) {
    Fail(url, "bad port '" + port + "' (1..65535)");
  }
  out->port = static_cast<uint16_t>(value);
}

}  // namespace

LinkUrl ParseLinkUrl(const std::string& url) {
  LinkUrl out;
  out.text = url;
  const std::size_t sep = url.find("://");
  if (sep == std::string::npos) Fail(url, kForms);
  const std::string scheme = url.substr(0, sep);
  const std::string rest = url.substr(sep + 3);
  if (scheme == "udp") {
    out.kind = LinkUrl::Kind::kUdpOut;
    SplitHostPort(url, rest, false, false, &out);
  } else if (scheme == "udpin") {
    out.kind = LinkUrl::Kind::kUdpIn;
    SplitHostPort(url, rest, true, true, &out);
  } else if (scheme == "serial") {
    out.kind = LinkUrl::Kind::kSerial;
    const std::size_t colon = rest.rfind(':');
    if (rest.empty() || rest[0] != '/' || colon == std::string::npos || colon == 1) {
      Fail(url, "expected serial:///dev/PATH:BAUD");
    }
    out.device = rest.substr(0, colon);
    const std::string baud = rest.substr(colon + 1);
    int value = 0;
    auto [end, ec] = std::from_chars(baud.data(), baud.data() + baud.size(), value);
    if (baud.empty() || ec != std::errc() || end != baud.data() + baud.size() ||
        !IsSupportedBaud(value)) {
      Fail(url, "bad baud '" + baud + "' (" + SupportedBauds() + ")");
    }
    out.baud = value;
  } else {
    Fail(url, "unknown scheme '" + scheme + "' (" + kForms + ")");
  }
  return out;
}

std::unique_ptr<Link> OpenLink(const LinkUrl& url) {
  if (url.kind == LinkUrl::Kind::kSerial) return std::make_unique<SerialLink>(url);
  return std::make_unique<UdpLink>(url);
}

std::unique_ptr<Link> OpenLink(const std::string& url) { return OpenLink(ParseLinkUrl(url)); }

}  // namespace airpilot::mavlink
