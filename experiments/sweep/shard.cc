#include "experiments/sweep/shard.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <string_view>

#include "common/errors.h"

namespace airpilot {

std::pair<int, int> ParseShard(const std::string& text) {
  // Digits only, read whole into 64 bits (from_chars reports what does not fit), then range
  // checked: sscanf's %d wrapped 4294967298 to 2.
  const auto bad = [&text](const std::string& why) {
    return BadInputError("--shard '" + text + "': " + why +
                         "; expected i/N with 0 <= i < N <= 2147483647, e.g. 0/4");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad("no '/'");
  auto number = [&](std::string_view digits, const char* what) {
    if (digits.empty() ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      throw bad(std::string(what) + " is not a non-negative integer");
    }
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec != std::errc() || end != digits.data() + digits.size() || v > 2147483647)
      throw bad(std::string(what) + " is past 2147483647");
    return v;
  };
  const std::string_view all(text);
  const int64_t i = number(all.substr(0, slash), "i");
  const int64_t n = number(all.substr(slash + 1), "N");
  if (n < 1) throw bad("N must be at least 1");
  if (i >= n) throw bad("i must be below N");
  return {static_cast<int>(i), static_cast<int>(n)};
}

}  // namespace airpilot
