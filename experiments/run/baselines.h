// Baselines: a controller name + config -> a factory of that controller, tuning the gains first
// for tuned-pid. The names, and the action mode each flies, are experiments/config/controllers.h's.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agents/baselines/controller.h"
#include "agents/baselines/gain_tuner.h"
#include "common/errors.h"
#include "envs/env_config.h"
#include "envs/quadrotor_model.h"
#include "experiments/config/baseline_params.h"

namespace airpilot {

using ControllerFactory = std::function<std::unique_ptr<agents::Controller>()>;

// fixed-pid at gains `g` (Kp, Ki, Kd) in `task`'s gains box; BadInputError outside it.
ControllerFactory FixedPid(const agents::Gains& g, const TaskParams& task);

// tuned-pid's search: the mean effective speed (0 for unsettled legs) over tune_targets training
// targets, less 0.1 x the mean navigation error as a tie-break, maximised by the CEM.
agents::GainTunerResult TunePidGains(std::shared_ptr<const QuadrotorModel> model,
                                     const EnvConfig& config, const BaselineParams& params);

// For px4-default, fixed-pid and tuned-pid (which tunes here). Throws BadInputError for
// another name.
ControllerFactory MakeBaseline(const std::string& name, std::shared_ptr<const QuadrotorModel> model,
                               const EnvConfig& config, const BaselineParams& params);

}  // namespace airpilot
