#include "experiments/sweep/stable_id.h"

#include <fmt/format.h>

namespace airpilot {

void StableHash::Add(const std::string& text) {
  for (unsigned char c : text) {
    h_ ^= c;
    h_ *= 1099511628211ull;
  }
}

std::string StableHash::Hex() const { return fmt::format("{:016x}", h_); }

std::string StableId(const std::string& text) {
  StableHash h;
  h.Add(text);
  return h.Hex();
}

}  // namespace airpilot
