// TrackParams: the `track` task's [track] section: the reference trajectory (shape, size,
// centre, height, period, waypoints), the episode's laps, the feed-forward switch and the reward
// variant; described into the config schema and validated there against the task's arena.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/params.h"
#include "envs/task_params.h"
#include "envs/track/reference_path.h"

namespace airpilot {

// "tracking" | "paper", parsed once (TrackParams::RewardKind); envs/track/track_reward.h.
enum class TrackRewardVariant { kTracking, kPaper };

struct TrackParams {
  std::string shape = "figure8";  // circle | figure8 | waypoints
  double center_x = 0.0;          // m, ENU, centre of the circle / figure-eight
  double center_y = 0.0;          // m, ENU
  double height = 1.5;            // m, ENU z of the circle / figure-eight
  double size = 2.0;              // m: circle radius; figure-eight half-width along x
  double period = 20.0;           // s, one lap
  // m, ENU, for shape = "waypoints": a closed polyline "x y z; x y z; ..." (back to the first).
  std::string waypoints = "0 0 1.5; 3 0 1.5; 3 3 1.5; 0 3 1.5";
  double laps = 2.0;                // laps of the reference per episode (its length: laps x period)
  bool feed_forward = true;         // the reference velocity added to the velocity / PX4 setpoint
  std::string reward = "tracking";  // tracking | paper
  double on_track_tolerance = 0.25;  // m: paper reward, the reference counts while this close
  double error_weight = 1.0;         // tracking reward: per metre of error per second

  void Describe(ParamList& p);
  // Own checks and the reference against `task`'s arena (keys of this section; related keys
  // of [task] as "task.arena_min").
  std::vector<ParamError> Validate(const TaskParams& task) const;

  // The choices as enums. An unknown string maps to the default; the schema reports it.
  PathShape ShapeKind() const;
  TrackRewardVariant RewardKind() const;
  // The reference these keys describe (the config must have passed Validate).
  ReferencePath Path() const;
  // Agent steps of an episode: laps x period at `agent_rate_hz`, rounded up (at least 1).
  int EpisodeSteps(double agent_rate_hz) const;
};

}  // namespace airpilot
