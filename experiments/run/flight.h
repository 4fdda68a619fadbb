// Flight: one DroneEnv + one Controller -> an episode flown to its end -> the legs' metrics and
// the episode's return. The loop shared by the main job, evaluation and tests.
#pragma once

#include <functional>
#include <vector>

#include "agents/baselines/controller.h"
#include "envs/drone_env.h"

namespace airpilot {

struct FlightResult {
  std::vector<LegMetrics> legs;
  double episode_return = 0.0;
  int steps = 0;
  bool terminated = false;
  bool truncated = false;
  uint32_t flags = 0;  // every StepFlag seen during the episode
};

// Resets the env and flies until the episode ends (task.episode_steps, a crash, divergence), or,
// with stop_at_first_leg, as soon as the first leg is done (settled or cut short).
// on_step, if set, sees the env after every agent step (for gain schedules and trajectories).
using StepObserver = std::function<void(const DroneEnv&)>;

// One agent step: the controller acts on the env's observation, target and measured position,
// and the env steps; obs holds the next observation after it.
StepResult StepWithController(DroneEnv& env, agents::Controller& controller,
                              std::vector<float>& obs, float* action);
FlightResult FlyEpisode(DroneEnv& env, agents::Controller& controller,
                        bool stop_at_first_leg = false, const StepObserver& on_step = {});
// Files one agent step of `env` (its result r) into `flight`: the step count, flags, a finished
// leg, the return. True when the episode is over: terminated, truncated, or, with
// stop_at_first_leg, its first leg done. FlyEpisode's end rule, for loops that step envs together.
bool FileStep(const DroneEnv& env, const StepResult& r, bool stop_at_first_leg,
              FlightResult& flight);

}  // namespace airpilot
