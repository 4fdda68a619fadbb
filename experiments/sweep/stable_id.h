// Text -> 16 hex digits of FNV-1a 64: the run, sweep and training ids (stable across builds and
// machines, unlike std::hash).
#pragma once

#include <cstdint>
#include <string>

namespace airpilot {

// 16 hex digits of FNV-1a 64 of text: the run and sweep ids.
std::string StableId(const std::string& text);

// FNV-1a 64 fed piece by piece: StableId of the concatenation, without holding it.
class StableHash {
 public:
  void Add(const std::string& text);
  std::string Hex() const;

 private:
  uint64_t h_ = 1469598103934665603ull;
};

}  // namespace airpilot
