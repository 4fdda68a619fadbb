// Path tools: a polyline (m, world) + the occupancy grid -> line-of-sight checks, shortcutting
// that keeps every segment on free cells, waypoints at a spacing, lengths and distances to the
// polyline (for the path-following error of missions).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "agents/planning/occupancy_grid.h"

namespace airpilot::planning {

using Polyline = std::vector<Eigen::Vector3d>;

// True when every cell whose interior the segment a-b passes through (3D DDA, Amanatides & Woo)
// is a free cell of the grid. Every point of such a segment lies in the closure of a free cell,
// so within sqrt(3)/2 resolution of a free cell's centre: the guarantee the grid path's own
// steps give (every step between neighbouring free cells passes this test).
bool SegmentFree(const OccupancyGrid& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// Greedy line of sight: from each kept vertex, the next one kept is the last of the following
// vertices that are all visible from it (SegmentFree). Never longer than the input (triangle
// inequality), and every output segment passes SegmentFree. The first and last vertices are kept.
Polyline Shortcut(const OccupancyGrid& grid, const Polyline& path);

// Every vertex of the path, with each segment split into equal pieces no longer than spacing.
// The waypoints lie on the path, so the straight lines between them are the path itself.
Polyline Waypoints(const Polyline& path, double spacing);

double PolylineLength(const Polyline& path);

// Distance from p to the nearest point of the polyline (a single point for one vertex).
double DistanceToPolyline(const Polyline& path, const Eigen::Vector3d& p);

// How a mission sends its waypoints: reach, the next one once the drone is within the acceptance
// radius of the current one; timed, waypoint k at k s (the paper's 1 Hz, kSetpointRateHz).
enum class SetpointMode { kReach, kTimed };

// The waypoint to fly to after an agent step that ended at `position`, `time_s` into the flight,
// flying to waypoints[current] (0 is the start): the next one on arrival at the current one
// (reach), or the one the clock has come to (timed); never past the last. What `airpilot
// mission` (in the env) and `airpilot fly --mission` (on a vehicle's telemetry) both call.
size_t NextWaypoint(SetpointMode mode, double acceptance_radius, const Polyline& waypoints,
                    size_t current, const Eigen::Vector3d& position, double time_s);

}  // namespace airpilot::planning
