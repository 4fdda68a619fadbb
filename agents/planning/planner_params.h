// PlannerParams: the [planner] table (grid resolution, drone size, step costs, shortcutting,
// waypoints, memory limit), described into the config schema like every params struct.
#pragma once

#include <string>
#include <vector>

#include "common/params.h"

namespace airpilot::planning {

// The rate the paper sends position setpoints at (section IV.B).
inline constexpr double kSetpointRateHz = 1.0;

struct PlannerParams {
  double resolution = 0.05;        // m, voxel edge
  double drone_radius = 0.26;      // m: holds the Clover's collision box (corners at 0.259 m)
  double safety_margin = 0.1;      // m, added to the radius when inflating obstacles and walls
  std::string step_cost = "true";  // true: 1, sqrt 2, sqrt 3 cells; uniform: 1 (the paper's Fig. 8)
  bool shortcut = true;            // line-of-sight shortcutting of the grid path
  double waypoint_spacing = 0.0;   // m; 0: cruise_speed / kSetpointRateHz (the paper's 1 Hz)
  double cruise_speed = 0.5;       // m/s, for the 1 Hz waypoints
  double max_memory_mb = 512;      // refuse grids whose estimated memory is larger

  void Describe(ParamList& p);
  std::vector<ParamError> Validate() const;

  double inflation() const { return drone_radius + safety_margin; }
  double spacing() const {
    return waypoint_spacing > 0 ? waypoint_spacing : cruise_speed / kSetpointRateHz;
  }
};

}  // namespace airpilot::planning
