// The checks of a run's config that compare keys of different sections: each section's own
// Validate() sees only its own struct, these see the task they fly in.
#pragma once

#include <string>
#include <vector>

#include "common/params.h"
#include "envs/task_params.h"
#include "experiments/config/baseline_params.h"
#include "experiments/config/run_params.h"

namespace airpilot {

// evaluation.targets = "fixed" flies every episode to evaluation.target: it must lie inside the
// arena (task.arena_min, task.arena_max), like the task's own targets; eval --target is that key.
std::vector<ParamError> ValidateEvaluationTarget(const EvaluationParams& evaluation,
                                                 const TaskParams& task);

// fixed-pid flies baselines.kp, ki, kd, and tuned-pid starts its search from them, as actions of
// the env's gain box: each must lie in task.kp_min..kp_max (ki, kd alike) for those controllers.
std::vector<ParamError> ValidateBaselineGains(const BaselineParams& baselines,
                                              const TaskParams& task,
                                              const std::string& controller);

}  // namespace airpilot
