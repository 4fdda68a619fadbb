#include "agents/planning/path_tools.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "agents/planning/planner_params.h"
#include "common/errors.h"

namespace airpilot::planning {

bool SegmentFree(const OccupancyGrid& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d pa = grid.ToGrid(a), pb = grid.ToGrid(b);
  Eigen::Vector3i cell = grid.CellOf(a);
  const Eigen::Vector3i end = grid.CellOf(b);
  if (!grid.Inside(cell) || grid.Blocked(cell)) return false;
  const Eigen::Vector3d d = pb - pa;
  const double kInf = std::numeric_limits<double>::infinity();
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = d[i] > 0 ? 1 : (d[i] < 0 ? -1 : 0);
    if (step[i] == 0) {
      t_max[i] = t_delta[i] = kInf;
      continue;
    }
    t_delta[i] = 1.0 / std::abs(d[i]);
    const double boundary = step[i] > 0 ? cell[i] + 1.0 : cell[i];
    t_max[i] = (boundary - pa[i]) / d[i];
  }
  // At most one step per cell boundary crossed; the bound also guards against rounding.
  const int max_steps = (end - cell).cwiseAbs().sum() + 3;
  for (int n = 0; n < max_steps && cell != end; ++n) {
    // The boundary met first; where several are met at once (the segment passes through an
    // edge or corner, as a grid path's diagonal steps do), the cell beyond all of them: the
    // segment only touches the cells beside. "At once" allows for the rounding of cell centres
    // in grid units, a billionth of the segment.
    const double t = std::min({t_max[0], t_max[1], t_max[2]});
    if (t > 1.0) break;  // rounding: b's cell is reached
    for (int i = 0; i < 3; ++i) {
      if (t_max[i] <= t + 1e-9) {
        cell[i] += step[i];
        t_max[i] += t_delta[i];
      }
    }
    if (!grid.Inside(cell) || grid.Blocked(cell)) return false;
  }
  return grid.Inside(end) && !grid.Blocked(end);
}

Polyline Shortcut(const OccupancyGrid& grid, const Polyline& path) {
  if (path.size() <= 2) return path;
  Polyline out = {path.front()};
  size_t anchor = 0;
  const size_t last = path.size() - 1;
  while (anchor < last) {
    size_t next = anchor + 1;  // a step of the input path: free by construction
    while (next < last && SegmentFree(grid, path[anchor], path[next + 1])) ++next;
    out.push_back(path[next]);
    anchor = next;
  }
  return out;
}

Polyline Waypoints(const Polyline& path, double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw BadInputError("planner: waypoint spacing must be positive and finite");
  }
  if (path.empty()) return {};
  Polyline out = {path.front()};
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d& a = path[i - 1];
    const Eigen::Vector3d& b = path[i];
    // A hair of slack, so that a segment of exactly k spacings gets k pieces, not k + 1.
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing - 1e-9)));
    for (int k = 1; k < pieces; ++k) out.push_back(a + (b - a) * (double(k) / pieces));
    out.push_back(b);
  }
  return out;
}

double PolylineLength(const Polyline& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

double DistanceToPolyline(const Polyline& path, const Eigen::Vector3d& p) {
  if (path.empty()) throw std::logic_error("DistanceToPolyline: empty path");
  double best = (p - path.front()).norm();
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d ab = path[i] - path[i - 1];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - path[i - 1]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (path[i - 1] + t * ab)).norm());
  }
  return best;
}

size_t NextWaypoint(SetpointMode mode, double acceptance_radius, const Polyline& waypoints,
                    size_t current, const Eigen::Vector3d& position, double time_s) {
  const size_t last = waypoints.size() - 1;
  if (mode == SetpointMode::kTimed) {
    // 1e-9: a clock summed from physics steps can read just under k s at k s, when waypoint
    // k + 1 is due (as on a vehicle's integer-millisecond clock).
    return std::min(last, 1 + static_cast<size_t>(std::max(0.0, time_s * kSetpointRateHz + 1e-9)));
  }
  if (current < last && (position - waypoints[current]).norm() <= acceptance_radius) {
    return current + 1;
  }
  return current;
}

}  // namespace airpilot::planning
