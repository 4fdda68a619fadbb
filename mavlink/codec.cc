#include "mavlink/codec.h"

#include <algorithm>
#include <stdexcept>

namespace airpilot::mavlink {
namespace {

// Each table's CRC_EXTRA, as written, equals the one its fields give: a field out of XML order,
// a wrong type or name fails the build.
template <class... M>
constexpr bool CrcExtrasMatch(MessageList<M...>) {
  return ((ComputeCrcExtra<M>() == M::kCrcExtra) && ...);
}
static_assert(CrcExtrasMatch(AllMessages{}), "a message table disagrees with its CRC_EXTRA");

template <class M>
inline constexpr auto kWireFields = FieldsInWireOrder<M>();

template <class... M>
constexpr auto MakeRegistry(MessageList<M...>) {
  std::array<MessageInfo, sizeof...(M)> out{
      MessageInfo{M::kId, M::kName, M::kCrcExtra, BaseLength<M>(), MaxLength<M>(),
                  std::span<const FieldInfo>(kWireFields<M>.data(), kWireFields<M>.size())}...};
  std::sort(out.begin(), out.end(),
            [](const MessageInfo& a, const MessageInfo& b) { return a.id < b.id; });
  return out;
}
constexpr auto kRegistry = MakeRegistry(AllMessages{});
static_assert(std::all_of(kRegistry.begin(), kRegistry.end(),
                          [](const MessageInfo& m) { return m.max_length <= kMaxPayload; }));

}  // namespace

const MessageInfo* FindMessage(uint32_t id) {
  auto it = std::lower_bound(kRegistry.begin(), kRegistry.end(), id,
                             [](const MessageInfo& m, uint32_t v) { return m.id < v; });
  return it != kRegistry.end() && it->id == id ? &*it : nullptr;
}

std::span<const MessageInfo> Messages() { return kRegistry; }

uint16_t Crc16(std::span<const uint8_t> bytes, uint16_t crc) {
  for (uint8_t b : bytes) crc = CrcAccumulate(b, crc);
  return crc;
}

Frame EncodeFrame(const MessageInfo& info, std::span<const uint8_t> payload, uint8_t seq,
                  uint8_t sysid, uint8_t compid, int version) {
  if (payload.size() > static_cast<std::size_t>(info.max_length)) {
    throw std::logic_error("mavlink: payload longer than the message");
  }
  Frame f;
  uint8_t* b = f.bytes.data();
  int n = static_cast<int>(payload.size());
  int header;
  if (version == 1) {
    if (info.id > 255) throw std::logic_error("mavlink: a v1 frame carries ids < 256 only");
    // v1 has no truncation and no extensions: the base fields, zero-filled.
    std::fill_n(b + kHeaderLengthV1, info.base_length, uint8_t{0});
    std::copy_n(payload.data(), std::min(n, info.base_length), b + kHeaderLengthV1);
    n = info.base_length;
    header = kHeaderLengthV1;
    b[0] = kStxV1;
    b[1] = static_cast<uint8_t>(n);
    b[2] = seq;
    b[3] = sysid;
    b[4] = compid;
    b[5] = static_cast<uint8_t>(info.id);
  } else {
    // Strip trailing zeros; "the first byte of the payload is never truncated".
    while (n > 1 && payload[n - 1] == 0) --n;
    if (n == 0) n = 1;  // an empty input payload: one zero byte
    header = kHeaderLengthV2;
    b[0] = kStxV2;
    b[1] = static_cast<uint8_t>(n);
    b[2] = 0;  // incompat flags: unsigned
    b[3] = 0;  // compat flags
    b[4] = seq;
    b[5] = sysid;
    b[6] = compid;
    b[7] = static_cast<uint8_t>(info.id & 0xFF);
    b[8] = static_cast<uint8_t>((info.id >> 8) & 0xFF);
    b[9] = static_cast<uint8_t>((info.id >> 16) & 0xFF);
    std::fill_n(b + header, n, uint8_t{0});
    std::copy_n(payload.data(), std::min<std::size_t>(n, payload.size()), b + header);
  }
  uint16_t crc = Crc16(std::span<const uint8_t>(b + 1, header - 1 + n));
  crc = CrcAccumulate(info.crc_extra, crc);
  b[header + n] = static_cast<uint8_t>(crc & 0xFF);
  b[header + n + 1] = static_cast<uint8_t>(crc >> 8);
  f.size = header + n + 2;
  return f;
}

}  // namespace airpilot::mavlink
