// The text of `--shard i/N` -> the pair (i, N), checked (digits only, nothing wraps).
#pragma once

#include <string>
#include <utility>

namespace airpilot {

// "i/N" -> (i, N); BadInputError naming --shard and the text unless both are plain
// decimal integers with 0 <= i < N <= 2147483647 (nothing wraps: 1/4294967298 is refused).
std::pair<int, int> ParseShard(const std::string& text);

}  // namespace airpilot
