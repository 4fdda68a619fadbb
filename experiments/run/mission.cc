#include "experiments/run/mission.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "common/errors.h"
#include "envs/drone_env.h"
#include "experiments/config/data_paths.h"
#include "experiments/run/flight.h"

namespace airpilot {
namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void CopyTo(const Eigen::Vector3d& v, Vec3Param& p) {
  for (int i = 0; i < 3; ++i) p[i] = v[i];
}

// Before the env is built: a plan to fly, and a controller whose actions the task takes.
void CheckMissionInputs(const std::vector<Eigen::Vector3d>& waypoints,
                        const agents::Controller& controller, const TaskParams& task) {
  if (waypoints.size() < 2) throw BadInputError("mission: the plan has no waypoints");
  if (controller.action_mode() != task.action_mode) {
    throw BadInputError("controller '" + controller.name() +
                        "' needs task.action_mode = " + controller.action_mode());
  }
}

// The distance from the drone to the planned path, summed over agent steps for the mean.
struct PathError {
  double sum = 0.0;
  int steps = 0;
};

// Obstacle geoms only (the floor is none): each contact step counted, each obstacle named once,
// in the order of its first contact.
void RecordObstacleContact(const mjModel* m, int geom, MissionResult& r) {
  if (geom < 0 || !IsObstacleGeom(m, geom)) return;
  ++r.obstacle_contacts;
  const std::string name = mj_id2name(m, mjOBJ_GEOM, geom);
  if (std::find(r.obstacles_touched.begin(), r.obstacles_touched.end(), name) ==
      r.obstacles_touched.end()) {
    r.obstacles_touched.push_back(name);
  }
}

// After each agent step: the flown sample, its distance from the planned path, obstacle contacts,
// and the env's crash / out-of-bounds / divergence flags, kept once seen.
void RecordStep(const DroneEnv& env, const std::vector<Eigen::Vector3d>& path, uint32_t flags,
                PathError& path_error, MissionResult& r) {
  const Eigen::Vector3d p = env.position();
  r.flown_m += (p - r.trajectory.samples.back().position).norm();
  r.trajectory.samples.push_back(SampleOf(env));
  const double error = planning::DistanceToPolyline(path, p);
  ++path_error.steps;
  path_error.sum += error;
  r.max_path_error_m = std::max(r.max_path_error_m, error);
  RecordObstacleContact(env.mj_model(), env.last_contact_geom(), r);
  r.crashed = r.crashed || (flags & kCrashed);
  r.out_of_bounds = r.out_of_bounds || (flags & kOutOfBounds);
  r.diverged = r.diverged || (flags & kDiverged);
}

// The flight's totals once it has ended; a diverged flight has no path errors or flown length
// (NaN), since its last state is no flight.
void FinishMissionResult(double flight_s, const PathError& path_error, MissionResult& r) {
  r.flight_s = flight_s;
  if (!r.reached_goal) r.time_s = r.flight_s;
  r.mean_path_error_m = path_error.steps > 0 ? path_error.sum / path_error.steps : 0.0;
  if (r.diverged) {
    r.mean_path_error_m = r.max_path_error_m = r.flown_m = std::nan("");
  }
}

}  // namespace

void AimTaskAlongPlan(const std::vector<Eigen::Vector3d>& waypoints, const SceneObstacles& scene,
                      double time_limit, TaskParams& task) {
  CopyTo(waypoints.front(), task.start);
  CopyTo(waypoints[1], task.first_target);
  CopyTo(scene.room.min, task.arena_min);
  CopyTo(scene.room.max, task.arena_max);
  task.random_targets = false;
  task.episode_steps =
      std::max(task.settle_steps + 1, static_cast<int>(std::ceil(time_limit * task.agent_rate_hz)));
}

void MissionParams::Describe(ParamList& p) {
  p.Add("start", start, "m", -1e3, 1e3,
        "ENU start of the path (plan and mission --start); inside the scene's room, not in an "
        "obstacle");
  p.Add("goal", goal, "m", -1e3, 1e3,
        "ENU goal of the path (plan and mission --goal); inside the scene's room, not in an "
        "obstacle");
  p.Add("seed", seed, "", 0, 2147483647,
        "env seed of the mission's flight: sensor noise, wind, randomisation (mission --seed)");
  p.AddChoice("setpoints", setpoints, {"reach", "timed"},
              "reach: next waypoint once within acceptance_radius; timed: waypoint k at k s "
              "(the paper's 1 Hz setpoints)");
  p.Add("acceptance_radius", acceptance_radius, "m", 0.01, 10,
        "distance to a waypoint that counts as reached (reach mode)");
  p.Add("time_limit", time_limit, "s", 1, 1e5, "simulated flight time before giving up");
}

std::vector<config::Section> MissionSections(MissionConfig& c, std::shared_ptr<ModelCache> cache) {
  std::vector<config::Section> sections = RunSections(c.run, std::move(cache));
  config::Section planner{"planner", {}, [&c] { return c.planner.Validate(); }};
  c.planner.Describe(planner.params);
  sections.push_back(std::move(planner));
  config::Section mission{"mission", {}, [&c] { return c.mission.Validate(); }};
  c.mission.Describe(mission.params);
  sections.push_back(std::move(mission));
  return sections;
}

std::string ResolveScenePath(const std::string& scene) {
  // A flag's path: from the working folder, then the data folder (data_paths.h).
  const DataPathSearch search = FindDataPath(scene, "");
  std::error_code ec;
  if (!search.found.empty() && std::filesystem::is_regular_file(search.found, ec)) {
    return search.found;
  }
  if (!search.found.empty()) {
    throw BadInputError("--scene " + scene +
                        " is not a regular file (a folder or a device): " + search.found);
  }
  throw BadInputError("--scene " + scene + ": " + search.NotFound());
}

ScenePlan PlanInScene(const mjModel* model, const std::string& source,
                      const planning::PlannerParams& params, const Eigen::Vector3d& start,
                      const Eigen::Vector3d& goal) {
  ScenePlan r;
  r.scene = ReadSceneObstacles(model, source);
  const auto t0 = std::chrono::steady_clock::now();
  planning::Planner planner(r.scene.room, r.scene.shapes, params);
  r.grid_ms = MillisecondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  r.plan = planner.Plan(start, goal);
  r.plan_ms = MillisecondsSince(t1);
  r.memory_bytes = planner.memory_bytes();
  r.dims = planner.grid().dims();
  return r;
}

MissionResult FlyMission(std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
                         const MissionParams& params, const SceneObstacles& scene,
                         const planning::PlanResult& plan, agents::Controller& controller,
                         uint64_t seed) {
  const std::vector<Eigen::Vector3d>& waypoints = plan.waypoints;
  CheckMissionInputs(waypoints, controller, config.task);
  AimTaskAlongPlan(waypoints, scene, params.time_limit, config.task);

  DroneEnv env(std::move(model), config, seed);
  std::vector<float> obs(env.observation_size());
  float action[DroneEnv::action_size()];
  env.Reset(obs.data());

  MissionResult r;
  r.trajectory.controller = controller.name();
  r.trajectory.planned_path = plan.path;
  r.trajectory.samples.push_back(SampleOf(env));
  PathError path_error;
  size_t current = 1;                                // the waypoint flown to; 0 is the start
  const SetpointMode mode = params.setpoint_mode();  // the choice read once, not per step
  for (;;) {
    const StepResult step = StepWithController(env, controller, obs, action);
    const StepInfo& info = env.info();
    RecordStep(env, plan.path, info.flags, path_error, r);
    if (current == waypoints.size() - 1 && (info.flags & kSettled)) {
      r.reached_goal = true;
      // The leg's start plus its settling time: when the drone entered the goal's tolerance for
      // good, not the settle_steps later step that confirmed it.
      r.time_s = env.time() - info.leg.duration_s + info.leg.settling_time_s;
      break;
    }
    if (step.terminated || step.truncated) break;
    // On the measured position, as the controller sees it (and as `airpilot fly --mission`
    // must, on a vehicle's estimate).
    const size_t next = planning::NextWaypoint(mode, params.acceptance_radius, waypoints, current,
                                               env.drone_state().measurement.position, env.time());
    if (next != current) {
      r.legs.push_back(env.task_state().leg.MetricsSoFar(false));  // cut short by the next one
      r.setpoints_sent += static_cast<int>(next - current);
      current = next;
      env.SetTarget(waypoints[current], obs.data());
    }
  }
  // The last leg: as the env reported it when it ended (settled, crashed, out of time), else as
  // it stands.
  const StepInfo& info = env.info();
  r.legs.push_back((info.flags & kLegDone) ? info.leg
                                           : env.task_state().leg.MetricsSoFar(r.crashed));
  FinishMissionResult(env.time(), path_error, r);
  return r;
}

}  // namespace airpilot
