// A file's bytes -> the seal File::Commit appends after them (a magic, the size, a CRC-32 of every
// byte before it) -> absent, matching or broken when the bytes are read back (docs/hdf5.md).
#pragma once

#include <string>
#include <string_view>

namespace airpilot::h5 {

// The seal File::Commit appends: absent (a file written by another program, or changed by one
// since), matching, or broken (damaged bytes).
enum class SealState { kNone, kMatches, kBroken };
SealState CheckSeal(const std::string& path);

// The seal at the end of `bytes`.
SealState SealOf(std::string_view bytes);

// Appends the seal of `bytes` (which must not carry one).
void AppendSeal(std::string& bytes);

}  // namespace airpilot::h5
