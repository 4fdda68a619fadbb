// Track evaluation: config + [track] + a controller -> K episodes of the track task (each the
// whole track.laps from the reference's start; episode k's env seeded seed + k: wind, noise,
// randomisation) -> each episode's TrackMetrics and their summary (docs/tracking.md). The same
// seeds for every controller, so that comparisons are paired. And the controllers on it: every
// name of experiments/config/controllers.h, tuned-pid tuned for tracking, steady-state the gains
// a policy holds once it tracks.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agents/baselines/controller.h"
#include "agents/baselines/gain_tuner.h"
#include "envs/track/track_env.h"
#include "experiments/config/baseline_params.h"
#include "experiments/run/baselines.h"
#include "experiments/run/policy_controller.h"

namespace airpilot {

struct TrackEvaluationResult {
  std::vector<TrackMetrics> episodes;
  std::vector<double> returns;
  TrackSummary summary;
};

// What a controller sees on the track task: the reference's position now as its target, the
// measured position, and the measured velocity relative to the reference's (so that -velocity
// is de/dt, as for a fixed target); moving_target set.
agents::ControllerInput TrackControllerInput(const TrackEnv& env, const std::vector<float>& obs);

// Flies `episodes` episodes, task.action_mode set to the controller's. make_controller is called
// once per episode, so stateful controllers start fresh. on_step(k, env) sees episode k's env
// after every agent step.
TrackEvaluationResult EvaluateTrack(std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
                                    const TrackParams& track,
                                    const ControllerFactory& make_controller, int episodes,
                                    uint64_t seed,
                                    const std::function<void(int, const TrackEnv&)>& on_step = {});

// tuned-pid for tracking: the CEM of TunePidGains (baselines.tune_*) from baselines.kp/ki/kd,
// maximising -(mean RMS error to the reference) over tune_targets episodes seeded tune_seed,
// less 1 m per crashed or diverged share (so that a gain set that fails is never the best).
agents::GainTunerResult TuneTrackingPidGains(std::shared_ptr<const QuadrotorModel> model,
                                             const EnvConfig& config, const TrackParams& track,
                                             const BaselineParams& params);

// steady-state for tracking: the policy flown over `episodes` episodes (gains mode), its gains
// averaged over every step after the first lap (where no start-up transient is left); over the
// whole episode when it is shorter than a lap.
agents::Gains TrackSteadyStateGains(const PolicyFunction& policy,
                                    std::shared_ptr<const QuadrotorModel> model,
                                    const EnvConfig& config, const TrackParams& track, int episodes,
                                    uint64_t seed);

// The controller `name` (experiments/config/controllers.h) on the track task: px4-default
// (PX4's position controller fed the reference's position, and its velocity as the feed-forward
// with track.feed_forward), fixed-pid, tuned-pid (TuneTrackingPidGains), paper-pid, and, with a
// `policy` trained on the track task in the controller's action mode, airpilot, steady-state
// (gains) and pure-drl (velocity). BadInputError for another name, or a policy controller without
// a policy.
ControllerFactory MakeTrackController(const std::string& name,
                                      std::shared_ptr<const QuadrotorModel> model,
                                      const EnvConfig& config, const TrackParams& track,
                                      const BaselineParams& params,
                                      const PolicyFunction& policy = {});

}  // namespace airpilot
