// MAVLink frames: a typed message -> Encode -> v2 frame bytes (CRC_EXTRA, trailing zeros
// stripped) -> a link; a link's bytes -> Parser (parser.h) -> Packet -> Decode<M> -> the message.
// Signing and routing are not supported (docs/mavlink.md).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string_view>

#include "mavlink/message_table.h"
#include "mavlink/messages.h"

namespace airpilot::mavlink {

constexpr uint8_t kStxV2 = 0xFD;
constexpr uint8_t kStxV1 = 0xFE;
constexpr int kHeaderLengthV2 = 10;  // STX .. msgid
constexpr int kHeaderLengthV1 = 6;
constexpr int kSignatureLength = 13;
constexpr int kMaxPayload = 255;
constexpr int kMaxFrame = kHeaderLengthV2 + kMaxPayload + 2 + kSignatureLength;  // 280
constexpr uint8_t kIncompatSigned = 0x01;

// What the registry knows of a message, for the parser and the tools.
struct MessageInfo {
  uint32_t id;
  std::string_view name;
  uint8_t crc_extra;
  int base_length;                    // without extensions: a v1 frame's length
  int max_length;                     // with extensions
  std::span<const FieldInfo> fields;  // wire order
};

// nullptr for an id the codec does not know.
const MessageInfo* FindMessage(uint32_t id);
std::span<const MessageInfo> Messages();

// One received frame: its header and its payload, zero-filled past len to 255 bytes (so that
// truncated fields and missing extensions read as zero).
struct Packet {
  int version = 2;  // 1 or 2
  uint8_t len = 0;  // as received
  uint8_t incompat_flags = 0;
  uint8_t compat_flags = 0;
  uint8_t seq = 0;
  uint8_t sysid = 0;
  uint8_t compid = 0;
  uint32_t msgid = 0;
  std::array<uint8_t, kMaxPayload> payload{};
};

// An encoded frame.
struct Frame {
  std::array<uint8_t, kMaxFrame> bytes{};
  int size = 0;
  std::span<const uint8_t> span() const { return {bytes.data(), static_cast<std::size_t>(size)}; }
};

uint16_t Crc16(std::span<const uint8_t> bytes, uint16_t crc = kCrcInit);

template <class M>
inline constexpr auto kXmlFields = FieldsInXmlOrder<M>();

// Writes m's fields at their wire offsets; returns the length with every field (MaxLength).
template <class M>
int EncodePayload(const M& m, std::span<uint8_t, kMaxPayload> out) {
  std::size_t i = 0;
  ForEachField(m, [&](std::string_view, const auto& value) {
    std::memcpy(out.data() + kXmlFields<M>[i++].offset, &value, sizeof(value));
  });
  return MaxLength<M>();
}

// The fields of a packet's payload (zero-filled tail) as M. The caller checks msgid == M::kId.
template <class M>
M DecodePayload(std::span<const uint8_t, kMaxPayload> payload) {
  M m;
  std::size_t i = 0;
  ForEachField(m, [&](std::string_view, auto& value) {
    std::memcpy(&value, payload.data() + kXmlFields<M>[i++].offset, sizeof(value));
  });
  return m;
}

// The message in p, or nothing when p holds another message.
template <class M>
std::optional<M> Decode(const Packet& p) {
  if (p.msgid != M::kId) return std::nullopt;
  return DecodePayload<M>(p.payload);
}

// Frames a payload: v2 strips trailing zeros (keeping at least one byte) and writes the 24-bit
// id; v1 (ids < 256) sends the base fields untruncated.
Frame EncodeFrame(const MessageInfo& info, std::span<const uint8_t> payload, uint8_t seq,
                  uint8_t sysid, uint8_t compid, int version = 2);

template <class M>
Frame Encode(const M& m, uint8_t seq, uint8_t sysid, uint8_t compid, int version = 2) {
  std::array<uint8_t, kMaxPayload> payload{};
  const int n = EncodePayload(m, payload);
  return EncodeFrame(*FindMessage(M::kId), std::span<const uint8_t>(payload.data(), n), seq, sysid,
                     compid, version);
}

// A sender's identity and its sequence number (+1 per frame, wrapping at 255).
class Encoder {
 public:
  Encoder(uint8_t sysid, uint8_t compid) : sysid_(sysid), compid_(compid) {}
  template <class M>
  Frame operator()(const M& m) {
    return Encode(m, seq_++, sysid_, compid_);
  }
  uint8_t sysid() const { return sysid_; }
  uint8_t compid() const { return compid_; }

 private:
  uint8_t sysid_;
  uint8_t compid_;
  uint8_t seq_ = 0;
};

// Calls fn.template operator()<M>() for the message type M whose id is id; false if none is.
template <class Fn, class... M>
bool VisitMessageType(uint32_t id, Fn&& fn, MessageList<M...>) {
  return ((id == M::kId ? (fn.template operator()<M>(), true) : false) || ...);
}
template <class Fn>
bool VisitMessageType(uint32_t id, Fn&& fn) {
  return VisitMessageType(id, fn, AllMessages{});
}

}  // namespace airpilot::mavlink
