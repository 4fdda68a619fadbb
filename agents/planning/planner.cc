#include "agents/planning/planner.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace airpilot::planning {
namespace {

std::string Point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

std::string Metres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v << " m";
  return s.str();
}

const char* FaceName(int axis, bool upper) {
  static const char* names[3][2] = {
      {"wall at the room's minimum x", "wall at the room's maximum x"},
      {"wall at the room's minimum y", "wall at the room's maximum y"},
      {"floor", "ceiling"}};
  return names[axis][upper ? 1 : 0];
}

}  // namespace

int64_t PlanningMemoryBytes(const Room& room, double resolution) {
  return DimsOf(room, resolution).padded_cells() * (1 + GridAStar::kBytesPerCell) +
         GridAStar::kFixedBytes;
}

Planner::Planner(const Room& room, std::vector<Shape> shapes, const PlannerParams& params)
    : shapes_(std::move(shapes)), params_(params) {
  std::vector<ParamError> errors = RangeErrorsOf(params_);
  if (errors.empty()) errors = params_.Validate();
  if (!errors.empty()) {
    throw PlanningError("planner." + errors.front().key + ": " + errors.front().message);
  }
  GridDims dims;
  try {
    dims = DimsOf(room, params_.resolution);
    for (const Shape& s : shapes_) CheckShape(s);
  } catch (const BadInputError& e) {
    throw PlanningError(e.what());
  }
  memory_bytes_ = PlanningMemoryBytes(room, params_.resolution);
  const double limit = params_.max_memory_mb * 1e6;
  if (static_cast<double>(memory_bytes_) > limit || dims.padded_cells() >= int64_t{0xffffffff}) {
    std::ostringstream s;
    s << "planner: a grid of " << dims.nx << " x " << dims.ny << " x " << dims.nz
      << " cells (resolution " << Metres(params_.resolution) << ") needs about "
      << static_cast<double>(memory_bytes_) / 1e6 << " MB, over the limit of "
      << params_.max_memory_mb << " MB (planner.max_memory_mb";
    s << (dims.padded_cells() >= int64_t{0xffffffff} ? "; and more cells than 32-bit indices hold"
                                                     : "")
      << "); use a coarser planner.resolution";
    throw PlanningError(s.str());
  }
  grid_ = std::make_unique<OccupancyGrid>(room, shapes_, params_.resolution, params_.inflation());
  search_ = std::make_unique<GridAStar>(*grid_);
}

void Planner::CheckClear(const char* what, const Eigen::Vector3d& p) const {
  const Room& room = grid_->room();
  const double inflation = params_.inflation();
  const std::string inflated = Metres(inflation) + " (planner.drone_radius + safety_margin)";
  if (!p.allFinite()) throw PlanningError(std::string("planner: ") + what + " is not finite");
  for (int a = 0; a < 3; ++a) {
    if (p[a] < room.min[a] || p[a] > room.max[a]) {
      throw PlanningError(std::string("planner: ") + what + " " + Point(p) +
                          " is outside the room " + Point(room.min) + " to " + Point(room.max));
    }
  }
  for (int a = 0; a < 3; ++a) {
    for (bool upper : {false, true}) {
      const double gap = upper ? room.max[a] - p[a] : p[a] - room.min[a];
      if (gap < inflation) {
        throw PlanningError(std::string("planner: ") + what + " " + Point(p) + " is " +
                            Metres(gap) + " from the " + FaceName(a, upper) +
                            ", nearer than the drone's inflation " + inflated);
      }
    }
  }
  for (const Shape& s : shapes_) {
    const double d = SignedDistance(s, p);
    if (d <= inflation) {
      throw PlanningError(
          std::string("planner: ") + what + " " + Point(p) +
          (d < 0 ? " is inside obstacle '" : " is inside the inflation of obstacle '") + s.name +
          "' (" + ShapeTypeName(s.type) + ", " + Metres(d) + " from its surface; inflated by " +
          inflated + ")");
    }
  }
}

PlanResult Planner::Plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
  CheckClear("start", start);
  CheckClear("goal", goal);
  const Eigen::Vector3i cells[2] = {grid_->CellOf(start), grid_->CellOf(goal)};
  const char* names[2] = {"start", "goal"};
  for (int e = 0; e < 2; ++e) {
    if (grid_->Blocked(cells[e])) {
      // Clear of every inflated obstacle itself, but its cell's centre is not.
      throw PlanningError(std::string("planner: ") + names[e] + " " + Point(e == 0 ? start : goal) +
                          " lies in a blocked grid cell, within half a cell of an inflated "
                          "obstacle or wall; move it or refine planner.resolution");
    }
  }
  const StepCosts costs = params_.step_cost == "uniform" ? StepCosts::Uniform() : StepCosts::True();
  const SearchResult found = search_->Search(cells[0], cells[1], costs);
  PlanResult r;
  r.expanded = found.expanded;
  if (!found.found) {
    throw PlanningError("planner: no collision-free path from start " + Point(start) + " to goal " +
                        Point(goal) + " with the drone inflated by " + Metres(params_.inflation()) +
                        " (searched " + std::to_string(found.expanded) + " reachable cells)");
  }
  r.cost_cells = static_cast<double>(found.cost) / kCostUnit;
  r.grid_path.push_back(start);
  for (const Eigen::Vector3i& c : found.cells) {
    const Eigen::Vector3d centre = grid_->CellCenter(c);
    if (centre != r.grid_path.back()) r.grid_path.push_back(centre);
  }
  if (goal != r.grid_path.back()) r.grid_path.push_back(goal);
  r.path = params_.shortcut ? Shortcut(*grid_, r.grid_path) : r.grid_path;
  r.waypoints = Waypoints(r.path, params_.spacing());
  r.grid_length_m = PolylineLength(r.grid_path);
  r.length_m = PolylineLength(r.path);
  return r;
}

}  // namespace airpilot::planning
