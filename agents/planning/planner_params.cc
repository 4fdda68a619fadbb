#include "agents/planning/planner_params.h"

#include <cmath>

namespace airpilot::planning {

void PlannerParams::Describe(ParamList& p) {
  p.Add("resolution", resolution, "m", 1e-3, 10, "edge of a grid cell");
  p.Add("drone_radius", drone_radius, "m", 0, 10,
        "radius of a sphere that holds the drone (the Clover's box corners: 0.259 m)");
  p.Add("safety_margin", safety_margin, "m", 0, 10,
        "added to drone_radius when inflating obstacles, walls, floor and ceiling; at least "
        "sqrt(3)/2 x resolution");
  p.AddChoice("step_cost", step_cost, {"true", "uniform"},
              "true: moves cost 1, sqrt 2, sqrt 3 cells; uniform: every move costs 1 (Fig. 8)");
  p.Add("shortcut", shortcut, "line-of-sight shortcutting of the grid path");
  p.Add("waypoint_spacing", waypoint_spacing, "m", 0, 1e3,
        "largest distance between waypoints; 0: cruise_speed x 1 s (the paper's 1 Hz setpoints)");
  p.Add("cruise_speed", cruise_speed, "m/s", 0.01, 20, "speed the 1 Hz waypoints are spaced for");
  p.Add("max_memory_mb", max_memory_mb, "MB", 1, 1e6,
        "largest estimated memory of grid and search; larger grids are refused before allocating");
}

std::vector<ParamError> PlannerParams::Validate() const {
  // A step between cell centres, or a shortcut through free cells, comes within half a cell
  // diagonal of blocked space: the margin must absorb that for the radius to hold everywhere.
  const double half_diagonal = std::sqrt(3.0) / 2.0 * resolution;
  if (safety_margin < half_diagonal) {
    return {{"safety_margin",
             "must be at least sqrt(3)/2 x resolution = " + std::to_string(half_diagonal) +
                 " m, or paths may pass closer than drone_radius",
             {"resolution"}}};
  }
  return {};
}

}  // namespace airpilot::planning
