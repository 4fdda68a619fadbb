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

}  // namespace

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
  if (waypoints.size() < 2) throw BadInputError("mission: the plan has no waypoints");
  if (controller.action_mode() != config.task.action_mode) {
    throw BadInputError("controller '" + controller.name() +
                        "' needs task.action_mode = " + controller.action_mode());
  }
  TaskParams& task = config.task;
  CopyTo(waypoints.front(), task.start);
  CopyTo(waypoints[1], task.first_target);
  CopyTo(scene.room.min, task.arena_min);
  CopyTo(scene.room.max, task.arena_max);
  task.random_targets = false;
  task.episode_steps = std::max(
      task.settle_steps + 1, static_cast<int>(std::ceil(params.time_limit * task.agent_rate_hz)));

  DroneEnv env(std::move(model), config, seed);
  std::vector<float> obs(env.observation_size());
  float action[DroneEnv::action_size()];
  env.Reset(obs.data());

  MissionResult r;
  r.trajectory.controller = controller.name();
  r.trajectory.planned_path = plan.path;
  r.trajectory.samples.push_back(SampleOf(env));
  const size_t last = waypoints.size() - 1;
  size_t current = 1;
  double error_sum = 0.0;
  int steps = 0;
  const mjModel* m = env.mj_model();
  for (;;) {
    const StepResult step = StepWithController(env, controller, obs, action);
    const StepInfo& info = env.info();
    ++steps;
    const Eigen::Vector3d p = env.position();
    r.flown_m += (p - r.trajectory.samples.back().position).norm();
    r.trajectory.samples.push_back(SampleOf(env));
    const double error = planning::DistanceToPolyline(plan.path, p);
    error_sum += error;
    r.max_path_error_m = std::max(r.max_path_error_m, error);
    const int touched = env.last_contact_geom();
    if (touched >= 0 && IsObstacleGeom(m, touched)) {
      ++r.obstacle_contacts;
      const std::string name = mj_id2name(m, mjOBJ_GEOM, touched);
      if (std::find(r.obstacles_touched.begin(), r.obstacles_touched.end(), name) ==
          r.obstacles_touched.end()) {
        r.obstacles_touched.push_back(name);
      }
    }
    r.crashed = r.crashed || (info.flags & kCrashed);
    r.out_of_bounds = r.out_of_bounds || (info.flags & kOutOfBounds);
    r.diverged = r.diverged || (info.flags & kDiverged);
    if (current == last && (info.flags & kSettled)) {
      r.reached_goal = true;
      r.time_s = env.time() - info.leg.duration_s + info.leg.settling_time_s;
      break;
    }
    if (step.terminated || step.truncated) break;
    // The next setpoint: on arrival (reach), or on the 1 Hz clock (timed).
    size_t next = current;
    if (params.setpoints == "reach") {
      if (current < last && (p - waypoints[current]).norm() <= params.acceptance_radius) {
        next = current + 1;
      }
    } else {
      next = std::min(last, 1 + static_cast<size_t>(env.time() * planning::kSetpointRateHz));
    }
    if (next != current) {
      r.setpoints_sent += static_cast<int>(next - current);
      current = next;
      env.SetTarget(waypoints[current], obs.data());
    }
  }
  r.flight_s = env.time();
  if (!r.reached_goal) r.time_s = r.flight_s;
  r.mean_path_error_m = steps > 0 ? error_sum / steps : 0.0;
  if (r.diverged) {
    r.mean_path_error_m = r.max_path_error_m = r.flown_m = std::nan("");
  }
  return r;
}

}  // namespace airpilot
