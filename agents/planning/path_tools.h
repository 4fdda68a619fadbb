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

}  // namespace airpilot::planning
