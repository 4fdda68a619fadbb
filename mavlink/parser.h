// A link's bytes -> Push -> Next -> Packets, every byte accounted for: a frame is either
// delivered or dropped with one reason, and bytes that start no frame are garbage. Resyncs as
// node-mavlink's splitter does: on a bad CRC it drops the start byte only and scans on.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "mavlink/codec.h"

namespace airpilot::mavlink {

enum class DropReason : uint8_t {
  kBadCrc,         // a known message whose checksum does not match (resync after its STX)
  kBadLength,      // checksum fine, but longer than the message (v1: shorter or longer)
  kUnknownId,      // an id the codec does not know, skipped by its length when the next
                   // frame starts right after it (else its STX counts as garbage)
  kSigned,         // incompat flag 0x01: signing is not supported
  kIncompatFlags,  // any other incompat flag, which MAVLink says to drop
  kTruncated,      // the input ended (EndOfInput: a datagram's end) inside a frame
  kGarbage,        // a run of bytes that starts no frame
  kCount,
};
std::string_view DropReasonName(DropReason r);  // "bad_crc", "bad_length", ...

struct ParserStats {
  uint64_t packets = 0;  // delivered
  uint64_t bytes = 0;    // pushed
  uint64_t garbage_bytes = 0;
  std::array<uint64_t, static_cast<int>(DropReason::kCount)> drops{};
  uint64_t drop(DropReason r) const { return drops[static_cast<int>(r)]; }
  uint64_t dropped() const;  // all reasons
};

class Parser {
 public:
  void Push(std::span<const uint8_t> bytes);
  // The next complete frame, or false when the pushed bytes hold none (yet).
  bool Next(Packet* out);
  // No more bytes follow those pushed (a datagram's end): Next then drops a partial frame as
  // kTruncated (resyncing after its start byte) and counts a pending garbage run, instead of
  // waiting for more. Push, EndOfInput, then Next until false; the next Push starts afresh.
  void EndOfInput();

  const ParserStats& stats() const { return stats_; }
  // The first drop since the last call (or ever), then cleared: why a datagram gave nothing.
  std::optional<DropReason> TakeFirstDrop();

 private:
  void Drop(DropReason r);
  void SkipGarbage(std::size_t n);
  void EndGarbageRun();

  std::vector<uint8_t> buffer_;
  std::size_t start_ = 0;  // first unread byte of buffer_
  bool in_garbage_ = false;
  bool end_of_input_ = false;
  std::optional<DropReason> first_drop_;
  ParserStats stats_;
};

}  // namespace airpilot::mavlink
