#include "mavlink/parser.h"

#include <algorithm>

namespace airpilot::mavlink {

std::string_view DropReasonName(DropReason r) {
  switch (r) {
    case DropReason::kBadCrc:
      return "bad_crc";
    case DropReason::kBadLength:
      return "bad_length";
    case DropReason::kUnknownId:
      return "unknown_id";
    case DropReason::kSigned:
      return "signed";
    case DropReason::kIncompatFlags:
      return "incompat_flags";
    case DropReason::kTruncated:
      return "truncated";
    case DropReason::kGarbage:
      return "garbage";
    case DropReason::kCount:
      break;
  }
  return "?";
}

uint64_t ParserStats::dropped() const {
  uint64_t n = 0;
  for (uint64_t d : drops) n += d;
  return n;
}

void Parser::Push(std::span<const uint8_t> bytes) {
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  } else if (start_ > 4096) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  stats_.bytes += bytes.size();
}

void Parser::Drop(DropReason r) {
  ++stats_.drops[static_cast<int>(r)];
  if (!first_drop_) first_drop_ = r;
}

void Parser::SkipGarbage(std::size_t n) {
  stats_.garbage_bytes += n;
  start_ += n;
  in_garbage_ = true;
}

void Parser::EndGarbageRun() {
  if (in_garbage_) Drop(DropReason::kGarbage);
  in_garbage_ = false;
}

std::optional<DropReason> Parser::TakeFirstDrop() {
  auto r = first_drop_;
  first_drop_.reset();
  return r;
}

bool Parser::Next(Packet* out) {
  for (;;) {
    const uint8_t* data = buffer_.data() + start_;
    const std::size_t avail = buffer_.size() - start_;
    // Find a start byte; what lies before it is garbage.
    std::size_t skip = 0;
    while (skip < avail && data[skip] != kStxV2 && data[skip] != kStxV1) ++skip;
    if (skip > 0) {
      SkipGarbage(skip);
      continue;
    }
    if (avail == 0) {
      if (end_of_input_) {
        EndGarbageRun();
        end_of_input_ = false;
        buffer_.clear();
        start_ = 0;
      }
      return false;
    }
    const bool v2 = data[0] == kStxV2;
    const std::size_t header = v2 ? kHeaderLengthV2 : kHeaderLengthV1;
    const uint8_t len = avail > 1 ? data[1] : 0;
    const uint8_t incompat = v2 && avail > 2 ? data[2] : 0;
    const std::size_t frame =
        header + len + 2 + ((incompat & kIncompatSigned) ? kSignatureLength : 0);
    if (avail < header || avail < frame) {
      if (!end_of_input_) return false;
      // The input ended inside it: drop its start byte and scan on, since it may have been a
      // false start before real frames.
      EndGarbageRun();
      Drop(DropReason::kTruncated);
      start_ += 1;
      continue;
    }
    const uint32_t msgid = v2 ? (data[7] | data[8] << 8 | data[9] << 16) : data[5];
    const MessageInfo* info = FindMessage(msgid);
    if (info == nullptr) {
      // No CRC_EXTRA to check it with. The codec knows few ids, so a false start (a torn
      // frame, noise) nearly always looks like an unknown one; skipping its claimed length
      // would swallow the real frames after it. A real frame ends where the next one starts
      // (or where the input ends): only then is it skipped whole.
      if (avail == frame && !end_of_input_) return false;  // its end is not known yet
      if (avail > frame && data[frame] != kStxV2 && data[frame] != kStxV1) {
        SkipGarbage(1);  // a false start: its STX is noise
        continue;
      }
      EndGarbageRun();
      Drop(DropReason::kUnknownId);
      start_ += frame;
      continue;
    }
    EndGarbageRun();
    uint16_t crc = Crc16(std::span<const uint8_t>(data + 1, header - 1 + len));
    crc = CrcAccumulate(info->crc_extra, crc);
    const uint16_t sent = data[header + len] | data[header + len + 1] << 8;
    if (crc != sent) {
      Drop(DropReason::kBadCrc);
      start_ += 1;  // resync: the frame may have been a false start
      continue;
    }
    start_ += frame;
    if (incompat & kIncompatSigned) {
      Drop(DropReason::kSigned);
      continue;
    }
    if (incompat != 0) {
      Drop(DropReason::kIncompatFlags);
      continue;
    }
    if (len > info->max_length || (!v2 && len < info->base_length)) {
      Drop(DropReason::kBadLength);
      continue;
    }
    out->version = v2 ? 2 : 1;
    out->len = len;
    out->incompat_flags = incompat;
    out->compat_flags = v2 ? data[3] : 0;
    out->seq = v2 ? data[4] : data[2];
    out->sysid = v2 ? data[5] : data[3];
    out->compid = v2 ? data[6] : data[4];
    out->msgid = msgid;
    std::copy_n(data + header, len, out->payload.begin());
    std::fill(out->payload.begin() + len, out->payload.end(), uint8_t{0});
    ++stats_.packets;
    return true;
  }
}

void Parser::EndOfInput() { end_of_input_ = true; }

}  // namespace airpilot::mavlink
