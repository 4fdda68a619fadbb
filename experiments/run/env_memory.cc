#include "experiments/run/env_memory.h"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>

#include "common/errors.h"
#include "envs/drone_env.h"

namespace airpilot {
namespace {

// MuJoCo pads every allocation to 64 bytes.
size_t Padded(size_t bytes) { return (bytes + 63) / 64 * 64; }

std::string Bytes(double b) {
  if (b >= 1024.0 * 1024 * 1024) return fmt::format("{:.1f} GiB", b / (1024.0 * 1024 * 1024));
  if (b >= 1024.0 * 1024) return fmt::format("{:.1f} MiB", b / (1024.0 * 1024));
  return fmt::format("{:.1f} KiB", b / 1024.0);
}

// Field `index` of /proc/self/statm in bytes (0: the address space, 5: data + stack); 0 if unread.
size_t StatmBytes(int index) {
  std::ifstream in("/proc/self/statm");
  size_t value = 0;
  for (int i = 0; i <= index && in >> value; ++i) {
  }
  return in ? value * static_cast<size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

void Least(AvailableMemory& a, size_t bytes, const std::string& source) {
  if (bytes < a.bytes) a = {bytes, source};
}

// A soft rlimit less what the process already uses of it.
void RlimitLeft(AvailableMemory& a, int resource, int statm_field, const std::string& source) {
  rlimit limit{};
  if (getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return;
  const size_t used = StatmBytes(statm_field);
  Least(a, limit.rlim_cur > used ? limit.rlim_cur - used : 0, source);
}

}  // namespace

EnvMemoryEstimate EstimateEnvMemory(const QuadrotorModel& model, const EnvConfig& config) {
  EnvMemoryEstimate e;
  // mj_makeData's three allocations; making one is the only way MuJoCo 2.2 tells its buffer size
  // (a few hundred KiB for one drone).
  mjData* d = mj_makeData(model.model());
  if (!d) throw std::runtime_error("MuJoCo could not make an mjData for " + model.path());
  e.mjdata_bytes = Padded(sizeof(mjData)) + Padded(d->nbuffer) + Padded(sizeof(mjtNum) * d->nstack);
  mj_deleteData(d);
  // The env's object (the drone, cascade and task are members) and its rows of the VecEnv's
  // observation, final observation and action matrices, reward, flags and info. What the env
  // allocates besides is measured by tests/experiments/run/env_memory_test.cc.
  const size_t floats = 2 * config.task.ObservationSize() + TaskParams::kActionSize + 1;
  e.own_bytes = sizeof(DroneEnv) + sizeof(StepInfo) + sizeof(void*) + floats * sizeof(float) + 2;
  return e;
}

AvailableMemory AvailableMemoryNow() {
  AvailableMemory a{SIZE_MAX, "no limit could be read"};
  {
    std::ifstream in("/proc/meminfo");
    std::string key;
    size_t kib = 0;
    std::string unit;
    while (in >> key >> kib) {
      std::getline(in, unit);
      if (key == "MemAvailable:") Least(a, kib * 1024, "MemAvailable in /proc/meminfo");
    }
  }
  RlimitLeft(a, RLIMIT_AS, 0, "the address-space limit (ulimit -v) less what is in use");
  RlimitLeft(a, RLIMIT_DATA, 5, "the data limit (ulimit -d) less what is in use");
  {
    std::ifstream max_in("/sys/fs/cgroup/memory.max"), current_in("/sys/fs/cgroup/memory.current");
    size_t max = 0, current = 0;
    if (max_in >> max && current_in >> current) {  // "max" (no limit) does not parse
      Least(a, max > current ? max - current : 0, "the cgroup's memory.max less memory.current");
    }
  }
  return a;
}

void CheckVecEnvMemory(const QuadrotorModel& model, const EnvConfig& config, int num_envs,
                       const AvailableMemory& available) {
  const EnvMemoryEstimate e = EstimateEnvMemory(model, config);
  const double total = static_cast<double>(e.per_env_bytes()) * num_envs;
  if (total <= static_cast<double>(available.bytes)) return;
  throw BadInputError(fmt::format(
      "vec_env.num_envs = {}: {} envs need about {} ({} per env: MuJoCo's mjData {} + the env's "
      "own {}), more than the {} this process may still take ({})",
      num_envs, num_envs, Bytes(total), Bytes(static_cast<double>(e.per_env_bytes())),
      Bytes(static_cast<double>(e.mjdata_bytes)), Bytes(static_cast<double>(e.own_bytes)),
      Bytes(static_cast<double>(available.bytes)), available.source));
}

}  // namespace airpilot
