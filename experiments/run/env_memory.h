// Memory for a VecEnv, checked before any env is made: the model + num_envs -> the bytes per
// env (MuJoCo's mjData: struct, buffer and stack, as mj_makeData sizes them; the env's own
// object and its rows of the VecEnv's batch buffers) and in all, against what the process may
// still take (/proc/meminfo's MemAvailable, the address-space and data limits of `ulimit -v` /
// `-d`, a cgroup v2 memory.max). Too many envs is bad input (exit 2, ValueError), refused with
// the estimate, before an allocation fails in MuJoCo or the kernel's OOM killer ends the process.
#pragma once

#include <cstddef>
#include <string>

#include "common/errors.h"
#include "envs/env_config.h"
#include "envs/quadrotor_model.h"

namespace airpilot {

struct EnvMemoryEstimate {
  size_t mjdata_bytes = 0;  // one env's mjData
  size_t own_bytes = 0;     // one env's object and batch rows
  size_t per_env_bytes() const { return mjdata_bytes + own_bytes; }
};

EnvMemoryEstimate EstimateEnvMemory(const QuadrotorModel& model, const EnvConfig& config);

struct AvailableMemory {
  size_t bytes = 0;    // SIZE_MAX where nothing could be read
  std::string source;  // which limit gave it, e.g. "MemAvailable in /proc/meminfo"
};

// The least of the limits above that could be read.
AvailableMemory AvailableMemoryNow();

// Throws BadInputError naming vec_env.num_envs, the estimate per env and in all, and the
// limit, where num_envs envs of `model` and `config` would not fit in `available`
// (AvailableMemoryNow() by default).
void CheckVecEnvMemory(const QuadrotorModel& model, const EnvConfig& config, int num_envs,
                       const AvailableMemory& available = AvailableMemoryNow());

}  // namespace airpilot
