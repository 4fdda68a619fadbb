#include "experiments/config/track_env_entry.h"

#include "envs/track/track_env.h"
#include "experiments/config/env_setup.h"

namespace airpilot {
namespace {

// The entry train.task chooses is this one (by the name this file gives it).
bool TrackChosen(const RunConfig& c) {
  const EnvEntry* e = c.FindEnvEntry();
  return e && e->name == kTrackEnvName;
}

}  // namespace

EnvEntry TrackEnvEntry() {
  EnvEntry e;
  e.name = kTrackEnvName;
  e.doc =
      "trajectory tracking: follow a circle, a figure-eight or a waypoint loop in time "
      "(docs/tracking.md)";
  e.drone = true;
  // [track]: its own checks always; the reference against the arena only when it is flown, so
  // that another task's arena never refuses a reference it does not fly. Written to the resolved
  // TOML only when chosen (other tasks' configs keep their text and run ids).
  e.sections = [](RunConfig& c) {
    config::Section s;
    s.name = "track";
    c.track.Describe(s.params);
    s.validate = [&c] {
      std::vector<ParamError> errors;
      TaskParams arena = c.env.task;
      if (!TrackChosen(c)) {
        // Own checks only: an arena the reference cannot leave.
        arena.arena_min = {-1e300, -1e300, -1e300};
        arena.arena_max = {1e300, 1e300, 1e300};
      }
      return c.track.Validate(arena);
    };
    s.written = [&c] { return TrackChosen(c); };
    return std::vector<config::Section>{std::move(s)};
  };
  e.vec_env_options = [](const RunConfig& c) { return VecEnvOptionsOf(c.env.vec_env); };
  e.vec_env_keys = {"vec_env.num_envs", "vec_env.threads", "vec_env.seed"};
  e.spec = [](const RunConfig& c) {
    core::EnvSpec spec =
        core::EnvSpec::Unbounded(c.env.task.ObservationSize(), TaskParams::kActionSize,
                                 c.track.EpisodeSteps(c.env.task.agent_rate_hz));
    SetActionBounds(c.env.task, spec);
    return spec;
  };
  e.make_vec_env = [](const RunConfig& c, std::shared_ptr<const QuadrotorModel> model,
                      const core::VecEnvOptions& o) -> std::unique_ptr<core::VectorEnv> {
    return std::make_unique<TrackVecEnv>(std::move(model), c.env, c.track, o);
  };
  // The run layer's evaluation of a policy: the mean return over train.eval_episodes episodes.
  // The task's own metric table (TrackMetrics) is experiments/run/track_evaluation.h's.
  e.evaluation = EvaluationKind::kEpisodeReturns;
  e.metrics = {"mean_return"};
  return e;
}

}  // namespace airpilot
