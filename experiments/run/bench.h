// Bench: model + VecEnv settings + time budget -> the rate of env steps and physics steps with
// the whole cascade, and of bare mj_step on the same model in the same process, per thread count.
#pragma once

#include <vector>

#include "envs/env_config.h"

namespace airpilot {

struct BenchOptions {
  int envs = 8;
  int max_threads = 2;   // thread counts 1..max_threads are measured
  double seconds = 2.0;  // per measurement; at least one step of every env
  int repeats = 3;       // alternating rounds; the median is reported
};

struct BenchResult {
  int threads = 1;
  double env_steps_per_s = 0.0;      // agent steps (0.04 s of flight each by default)
  double physics_steps_per_s = 0.0;  // MuJoCo steps with the cascade, rotor model and task
  double raw_mj_step_per_s = 0.0;    // bare mj_step, one mjData per thread, same model
  double ratio = 0.0;                // physics / raw
  // Building the envs and the warm-up step, outside the measured seconds: it grows with the env
  // count (MuJoCo clears each env's memory when it is made and reset: about 0.6 ms per env on the
  // project's machine), so many envs take longer than --seconds.
  double setup_s = 0.0;
};

std::vector<BenchResult> RunBench(const EnvConfig& config, const BenchOptions& options);

}  // namespace airpilot
