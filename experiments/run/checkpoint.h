// Checkpoint file: the run's resolved config (TOML) + the PPO trainer's state + the env's state
// + the training curves, in one versioned binary file. Written to a temporary name and renamed,
// so that a kill never leaves a half-written checkpoint under the real name.
#pragma once

#include <functional>
#include <istream>
#include <ostream>
#include <string>

namespace airpilot {

inline constexpr char kCheckpointMagic[] = "AIRPILOT-CHECKPOINT";
// 2: the pendulum's env state is the generic VecEnv's (envs/core), not its own format.
inline constexpr int kCheckpointVersion = 2;

// Writes `path` atomically: body(stream) writes everything after the header.
void WriteCheckpointFile(const std::string& path, const std::string& config_toml,
                         const std::function<void(std::ostream&)>& body);

// Opens `path`, checks the header and returns the config; `body(stream)` then reads the rest
// (or, with whole_file false, as much of it as it needs). Throws std::invalid_argument naming the
// file for a missing, foreign, truncated or corrupt file (std::invalid_argument: bad input).
std::string ReadCheckpointFile(const std::string& path,
                               const std::function<void(std::istream&)>& body,
                               bool whole_file = true);

}  // namespace airpilot
