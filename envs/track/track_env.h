// TrackEnv: the drone env over the `track` task (DroneTaskEnv<TrackTask>, the drone unchanged),
// and its VecEnv built from the drone's config + [track] (env i seeded config.vec_env.seed + i).
#pragma once

#include <memory>
#include <utility>

#include "envs/core/vec_env.h"
#include "envs/drone_env.h"
#include "envs/drone_vec_env.h"
#include "envs/track/track_task.h"

namespace airpilot {

// Instantiated where used (not explicitly: DroneTaskEnv's goto-only members, SetTarget and
// target(), would not compile for a task without legs).
using TrackEnv = DroneTaskEnv<TrackTask>;

inline TrackTask::Params TrackParamsOf(const EnvConfig& config, const TrackParams& track) {
  return TrackTask::Params(config.task, config.reward, track);
}

class TrackVecEnv : public core::VecEnv<TrackEnv> {
 public:
  // `options.num_envs` envs, env i seeded options.seed + i (the registry's way).
  TrackVecEnv(std::shared_ptr<const QuadrotorModel> model, const EnvConfig& config,
              const TrackParams& track, const core::VecEnvOptions& options)
      : core::VecEnv<TrackEnv>(options, model, config, TrackParamsOf(config, track)) {}
  // As config.vec_env says.
  TrackVecEnv(std::shared_ptr<const QuadrotorModel> model, const EnvConfig& config,
              const TrackParams& track)
      : TrackVecEnv(std::move(model), config, track, VecEnvOptionsOf(config.vec_env)) {}
};

}  // namespace airpilot
