// The env registry's "track" entry: the track task (envs/track/) on the drone, with its own
// [track] section (RunConfig::track), its spec and its VecEnv. Registered by one line in
// BuiltinEnvs() (env_registry.cc).
#pragma once

#include "experiments/config/env_registry.h"

namespace airpilot {

inline constexpr char kTrackEnvName[] = "track";

EnvEntry TrackEnvEntry();

}  // namespace airpilot
