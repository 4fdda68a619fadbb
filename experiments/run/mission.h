// Mission: a scene file + start and goal + [planner] params -> the planned path (PlanInScene);
// then the path's waypoints flown by a controller in that scene as setpoints (FlyMission) ->
// the flight as a Trajectory (with the planned path), obstacle contacts, path-following error
// and time. What `airpilot plan` and `airpilot mission` run.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "agents/baselines/controller.h"
#include "agents/planning/path_tools.h"
#include "agents/planning/planner.h"
#include "common/errors.h"
#include "common/params.h"
#include "envs/env_config.h"
#include "envs/leg_metrics.h"
#include "envs/quadrotor_model.h"
#include "envs/trajectory.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/section.h"
#include "experiments/run/scene_obstacles.h"

namespace airpilot {

using planning::SetpointMode;  // agents/planning/path_tools.h

// The [mission] table: where the mission (and `airpilot plan`) goes, the flight's seed and how
// setpoints are sent. Start, goal and seed are here, not only on the command line, so that a
// mission's stored config reruns it; the planner checks that both lie in the scene's room.
struct MissionParams {
  Vec3Param start = {0.5, 0.5, 1.0};  // m, ENU
  Vec3Param goal = {9.5, 9.5, 1.5};   // m, ENU
  int seed = 0;                       // env seed of the flight
  // reach: the next waypoint once the drone is within acceptance_radius of the current one;
  // timed: waypoint k at k s (the paper's 1 Hz), whether or not the drone has kept up.
  std::string setpoints = "reach";
  SetpointMode setpoint_mode() const {
    return setpoints == "timed" ? SetpointMode::kTimed : SetpointMode::kReach;
  }
  double acceptance_radius = 0.15;  // m
  double time_limit = 240;          // s of simulated flight before the mission is given up

  void Describe(ParamList& p);
  std::vector<ParamError> Validate() const { return {}; }
};

// What plan and mission read from their config: the run's sections plus [planner], [mission].
struct MissionConfig {
  RunConfig run;
  planning::PlannerParams planner;
  MissionParams mission;
};
std::vector<config::Section> MissionSections(MissionConfig& config,
                                             std::shared_ptr<ModelCache> cache = nullptr);

// --scene: as given when it exists from the working directory, else from the project root (as
// model.path); BadInputError naming it when neither exists.
std::string ResolveScenePath(const std::string& scene);

struct ScenePlan {
  SceneObstacles scene;
  planning::PlanResult plan;
  double grid_ms = 0.0;  // building the inflated grid
  double plan_ms = 0.0;  // search, shortcut and waypoints
  int64_t memory_bytes = 0;
  planning::GridDims dims;
};

// Reads the scene's room and obstacles, builds the grid and plans; PlanningError (bad input)
// for endpoints in obstacles or outside the room, no path, or a grid over the memory limit.
ScenePlan PlanInScene(const mjModel* model, const std::string& source,
                      const planning::PlannerParams& params, const Eigen::Vector3d& start,
                      const Eigen::Vector3d& goal);

// The env's task as a mission flies it: from the plan's start toward its first waypoint, in the
// scene's room as the arena, with no random targets (the mission sends each next waypoint itself)
// and an episode as long as time_limit (but long enough to settle once). What `airpilot mission`
// and `airpilot fly --mission` both fly.
void AimTaskAlongPlan(const std::vector<Eigen::Vector3d>& waypoints, const SceneObstacles& scene,
                      double time_limit, TaskParams& task);

struct MissionResult {
  Trajectory trajectory;      // one sample per agent step (the first after reset), planned_path set
  bool reached_goal = false;  // settled at the goal (task.settle_steps within task.tolerance)
  double time_s = 0.0;        // until the drone settled at the goal (or the flight's end)
  double flight_s = 0.0;      // simulated time flown
  int setpoints_sent = 0;     // waypoints after the start sent as the target
  int obstacle_contacts = 0;  // agent steps in which the drone touched an obstacle geom
  std::vector<std::string> obstacles_touched;  // their names, in order of first contact
  bool crashed = false;  // any contact (floor included) or tilt past task.crash_tilt
  bool out_of_bounds = false;
  // The physics went non-finite (or ran away): the flight ended there, and the path errors and the
  // flown length are NaN (JSON null), not the numbers of a state that is no flight.
  bool diverged = false;
  double mean_path_error_m = 0.0;  // distance from the drone to the planned polyline
  double max_path_error_m = 0.0;
  double flown_m = 0.0;  // length of the flown trajectory
  // One leg per waypoint flown to (the env's leg metrics), each cut short when the next waypoint
  // was sent; the last as the flight ended.
  std::vector<LegMetrics> legs;
};

// Flies `plan` in the scene of `model` (which must be the scene the plan was made in). The env
// is configured from `config` with the mission's start, first waypoint, room as arena, no random
// targets, and an episode as long as params.time_limit. Ends when the drone settles at the goal,
// crashes (the env terminates on contact), leaves the room or runs out of time.
MissionResult FlyMission(std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
                         const MissionParams& params, const SceneObstacles& scene,
                         const planning::PlanResult& plan, agents::Controller& controller,
                         uint64_t seed);

}  // namespace airpilot
