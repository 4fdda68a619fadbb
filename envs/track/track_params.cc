#include "envs/track/track_params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace airpilot {

void TrackParams::Describe(ParamList& p) {
  p.AddChoice("shape", shape, {"circle", "figure8", "waypoints"},
              "reference: circle; figure8 (Gerono's lemniscate); waypoints (closed polyline, "
              "trapezoidal speed per segment)");
  p.Add("center_x", center_x, "m", -1e3, 1e3, "ENU x of the circle / figure-eight centre");
  p.Add("center_y", center_y, "m", -1e3, 1e3, "ENU y of the circle / figure-eight centre");
  p.Add("height", height, "m", -1e3, 1e3, "ENU z of the circle / figure-eight");
  p.Add("size", size, "m", 0, 1e3, "circle radius; figure-eight half-width along x (> 0)");
  p.Add("period", period, "s", -1e6, 1e6, "time of one lap (> 0)");
  p.Add("waypoints", waypoints,
        "shape = waypoints: \"x y z; x y z; ...\" (m, ENU), flown as a closed loop");
  p.Add("laps", laps, "", 0, 1e4, "laps of the reference per episode (> 0)");
  p.Add("feed_forward", feed_forward,
        "add the reference velocity to the velocity setpoint (gains / velocity modes) or give it "
        "to PX4 as the velocity feed-forward (position mode)");
  p.AddChoice("reward", reward, {"tracking", "paper"},
              "tracking: -error_weight x error x dt per step; paper: Eq. 8-10 per lap on the "
              "distance flown on track (docs/tracking.md)");
  p.Add("on_track_tolerance", on_track_tolerance, "m", 1e-4, 1e3,
        "paper reward: the reference's progress counts while the drone is this close");
  p.Add("error_weight", error_weight, "1/(m s)", 0, 1e6,
        "tracking reward: penalty per metre of error per second");
}

PathShape TrackParams::ShapeKind() const {
  if (shape == "circle") return PathShape::kCircle;
  if (shape == "waypoints") return PathShape::kWaypoints;
  return PathShape::kFigureEight;
}

TrackRewardVariant TrackParams::RewardKind() const {
  return reward == "paper" ? TrackRewardVariant::kPaper : TrackRewardVariant::kTracking;
}

ReferencePath TrackParams::Path() const {
  const Eigen::Vector3d center(center_x, center_y, height);
  switch (ShapeKind()) {
    case PathShape::kCircle:
      return ReferencePath::Circle(center, size, period);
    case PathShape::kFigureEight:
      return ReferencePath::FigureEight(center, size, period);
    case PathShape::kWaypoints:
      break;
  }
  std::vector<Eigen::Vector3d> points;
  std::string error;
  ParseWaypoints(waypoints, points, error);
  return ReferencePath::Waypoints(points, period);
}

int TrackParams::EpisodeSteps(double agent_rate_hz) const {
  // The small slack keeps 2 laps of 20 s at 25 Hz at 1000 steps, not 1001 by rounding.
  const double steps = std::ceil(laps * period * agent_rate_hz - 1e-9);
  return steps < 1.0 ? 1 : static_cast<int>(std::min(steps, 1e9));
}

std::vector<ParamError> TrackParams::Validate(const TaskParams& task) const {
  std::vector<ParamError> errors;
  if (!(period > 0.0)) errors.push_back({"period", "must be > 0 s (the time of one lap)"});
  if (!(laps > 0.0)) errors.push_back({"laps", "must be > 0"});
  const PathShape kind = ShapeKind();
  if (kind != PathShape::kWaypoints && !(size > 0.0)) {
    errors.push_back({"size", "must be > 0 m for shape = \"" + shape + "\"", {"shape"}});
  }
  if (kind == PathShape::kWaypoints) {
    std::vector<Eigen::Vector3d> points;
    std::string error;
    if (!ParseWaypoints(waypoints, points, error)) {
      errors.push_back({"waypoints", error, {"shape"}});
    } else if (ReferencePath::Waypoints(points, 1.0).lap_length() <= 0.0) {
      errors.push_back({"waypoints", "are all the same point: a loop of zero length", {"shape"}});
    }
  }
  if (!errors.empty()) return errors;
  if (laps * period * task.agent_rate_hz > 1e7) {
    errors.push_back({"laps", "laps x period is more than 1e7 agent steps", {"period"}});
  }
  // The reference must stay strictly inside the arena (a point on its face terminates). The
  // error is on the key that places the curve on that axis, so that it names what to change.
  const ReferencePath path = Path();
  const Eigen::Vector3d lo = path.bounds_min(), hi = path.bounds_max();
  const char* axis_names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (lo[i] > task.arena_min[i] && hi[i] < task.arena_max[i]) continue;
    std::string key;
    std::vector<std::string> related = {"task.arena_min", "task.arena_max", "shape"};
    if (kind == PathShape::kWaypoints) {
      key = "waypoints";
    } else if (i == 2) {
      key = "height";
    } else {
      key = "size";
      related.push_back(i == 0 ? "center_x" : "center_y");
    }
    char range[160];
    std::snprintf(range, sizeof range, "reaches %s in [%g, %g] m, outside the arena's (%g, %g)",
                  axis_names[i], lo[i], hi[i], task.arena_min[i], task.arena_max[i]);
    errors.push_back(
        {key, std::string("the reference trajectory leaves the arena: it ") + range, related});
    break;  // one axis is enough to say what to change
  }
  return errors;
}

}  // namespace airpilot
