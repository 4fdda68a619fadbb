// Checkpoint file: the run's resolved config (TOML) + the PPO trainer's state + the env's state
// + the training curves, in one versioned binary file ending in a CRC-32 (zlib) of all its bytes.
// Written whole through common/atomic_file.h, so that a kill or a full disk never leaves a
// half-written checkpoint under the real name (nor a temporary file).
#pragma once

#include <functional>
#include <istream>
#include <ostream>
#include <string>

#include "common/errors.h"

namespace airpilot {

inline constexpr char kCheckpointMagic[] = "AIRPILOT-CHECKPOINT";
// 2: the pendulum's env state is the generic VecEnv's (envs/core), not its own format.
// 3: a CRC-32 of the whole file follows the end marker.
// 4: the env states and the training curves are written member by member (no padding bytes),
//    the drone's state apart from the task's, each followed by its byte count.
inline constexpr int kCheckpointVersion = 4;

// Writes `path` atomically: body(stream) writes everything after the header.
void WriteCheckpointFile(const std::string& path, const std::string& config_toml,
                         const std::function<void(std::ostream&)>& body);

// Opens `path`, checks the header and returns the config; `body(stream)` then reads the rest
// (or, with whole_file false, as much of it as it needs). Throws BadInputError naming the
// file for a missing, foreign, truncated or corrupt file, one whose CRC-32 fails, and (through
// body) one whose weights are not finite (BadInputError: bad input).
std::string ReadCheckpointFile(const std::string& path,
                               const std::function<void(std::istream&)>& body,
                               bool whole_file = true);

}  // namespace airpilot
