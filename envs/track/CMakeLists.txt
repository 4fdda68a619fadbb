# The `track` task: a reference trajectory flown by the drone (docs/tracking.md).
airpilot_library(airpilot_track
  SOURCES reference_path.cc track_metrics.cc track_params.cc track_reward.cc
      track_task.cc
  HEADERS reference_path.h track_env.h track_metrics.h track_params.h track_reward.h
      track_task.h
  DEPS airpilot_envs)
