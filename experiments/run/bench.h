// Bench: model + VecEnv settings + time budget -> the rate of env steps and physics steps with
// the whole cascade, and of bare mj_step on the same model in the same process, per thread count.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "envs/env_config.h"

namespace airpilot {

// What bare mj_step steps. kFlight: the states the env flies through (each run of one agent
// step's physics steps starts from an env's current state, its controls held), so that both
// sides pay for the same physics; kHover: the hover keyframe turned to 30 deg yaw and 1 deg roll,
// the reference before 2026-12-19. MuJoCo's cost depends on the state: at the keyframe's exact
// identity rotation it takes shortcuts worth some 15-20 %.
enum class BenchReference { kFlight, kHover };

struct BenchOptions {
  int envs = 8;
  BenchReference reference = BenchReference::kFlight;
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

// Copies what mj_step reads of a state (the step state of envs/step_state.h and the applied
// forces) from one mjData of model m to another: stepping the copy then gives the same numbers.
void CopyReferenceState(const mjModel* m, const mjData* from, mjData* to);

std::vector<BenchResult> RunBench(const EnvConfig& config, const BenchOptions& options);

}  // namespace airpilot
