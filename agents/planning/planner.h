// Planner: room + obstacle shapes + PlannerParams -> (memory check, inflated occupancy grid)
// -> for a start and goal in metres: checked endpoints, the A* grid path, its shortcut and the
// waypoints. Bad input (endpoints in or near obstacles or outside the room, no path, a grid
// over the memory limit) throws PlanningError with a message that names the place.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "agents/planning/grid_astar.h"
#include "agents/planning/occupancy_grid.h"
#include "agents/planning/path_tools.h"
#include "agents/planning/planner_params.h"
#include "agents/planning/shapes.h"
#include "common/errors.h"

namespace airpilot::planning {

// Bad input to the planner (BadInputError, so commands report it as bad input).
class PlanningError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

struct PlanResult {
  Polyline grid_path;  // start, the centres of the search's cells, goal
  Polyline path;       // grid_path shortcut (or grid_path itself without shortcutting)
  Polyline waypoints;  // on `path`, at most params.spacing() apart
  double grid_length_m = 0.0;
  double length_m = 0.0;    // of `path`
  double cost_cells = 0.0;  // the search's cost in cell steps (true or uniform costs)
  int64_t expanded = 0;
};

// The grid and search memory of a room at a resolution, estimated before allocating: the
// occupancy byte plus GridAStar's workspace per padded cell, and the open list's fixed ring.
int64_t PlanningMemoryBytes(const Room& room, double resolution);

class Planner {
 public:
  // Checks the params and memory, then builds the grid; throws PlanningError.
  Planner(const Room& room, std::vector<Shape> shapes, const PlannerParams& params);

  PlanResult Plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal);

  const OccupancyGrid& grid() const { return *grid_; }
  const std::vector<Shape>& shapes() const { return shapes_; }
  const PlannerParams& params() const { return params_; }
  int64_t memory_bytes() const { return memory_bytes_; }

  // Throws PlanningError, naming `what` ("start", "goal") and the obstacle or wall, if a drone
  // centred at p would come within the inflation of an obstacle or a face of the room.
  void CheckClear(const char* what, const Eigen::Vector3d& p) const;

 private:
  std::vector<Shape> shapes_;
  PlannerParams params_;
  int64_t memory_bytes_ = 0;
  std::unique_ptr<OccupancyGrid> grid_;
  std::unique_ptr<GridAStar> search_;
};

}  // namespace airpilot::planning
