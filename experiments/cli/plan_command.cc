// `airpilot plan`: scene file + start + goal + [planner] config -> the inflated grid and the
// A* path through it -> the path, its length and the planning time, as text or one JSON object.
#include <fmt/format.h>

#include <memory>

#include "experiments/cli/cli_common.h"
#include "experiments/cli/flag_overrides.h"
#include "experiments/config/config_loader.h"
#include "experiments/results/json_writer.h"
#include "experiments/run/mission.h"

namespace airpilot {
namespace {

// --start, --goal and --resolution stand for mission.start, mission.goal and planner.resolution
// (flag_overrides.h).
struct PlanOptions {
  CommonOptions common;
  std::string scene;
};

void WritePoints(JsonWriter& j, const char* key, const planning::Polyline& points) {
  j.BeginArray(key);
  for (const Eigen::Vector3d& p : points) j.Vector3(nullptr, p);
  j.EndArray();
}

int RunPlan(const PlanOptions& o, const CLI::App& cmd) {
  FlagOverrides flags(cmd);
  flags.Add("--start", {"mission.start"});
  flags.Add("--goal", {"mission.goal"});
  flags.Add("--resolution", {"planner.resolution"});
  MissionConfig config;
  std::vector<config::Section> sections = MissionSections(config);
  config::LoadConfig(o.common.config, o.common.sets, sections, {}, flags.list());
  const std::string path = ResolveScenePath(o.scene);
  const ModelPtr model = LoadSceneModel(path);  // any scene: the drone is not needed to plan
  const Eigen::Vector3d start(config.mission.start.data()), goal(config.mission.goal.data());
  const ScenePlan p = PlanInScene(model.get(), path, config.planner, start, goal);
  const planning::PlanResult& r = p.plan;
  if (o.common.json) {
    JsonWriter j;
    j.BeginObject().Value("scene", path).Vector3("start", start).Vector3("goal", goal);
    WritePoints(j, "path", r.path);
    j.Value("length_m", r.length_m)
        .Value("plan_ms", p.plan_ms)
        .Value("expanded", static_cast<long>(r.expanded))
        .Value("grid_path_length_m", r.grid_length_m)
        .Value("cost_cells", r.cost_cells)
        .Value("step_cost", config.planner.step_cost)
        .Value("grid_ms", p.grid_ms)
        .BeginArray("grid")
        .Value(nullptr, p.dims.nx)
        .Value(nullptr, p.dims.ny)
        .Value(nullptr, p.dims.nz)
        .EndArray()
        .Value("resolution_m", config.planner.resolution)
        .Value("inflation_m", config.planner.inflation())
        .Value("memory_mb", p.memory_bytes / 1e6)
        .Value("obstacles", static_cast<int>(p.scene.shapes.size()));
    WritePoints(j, "waypoints", r.waypoints);
    j.EndObject();
    fmt::print("{}\n", j.str());
    return kExitOk;
  }
  fmt::print(
      "scene {}: {} obstacles; grid {} x {} x {} at {} m, drone inflated by {} m "
      "(about {:.1f} MB, built in {:.1f} ms)\n",
      path, p.scene.shapes.size(), p.dims.nx, p.dims.ny, p.dims.nz, config.planner.resolution,
      config.planner.inflation(), p.memory_bytes / 1e6, p.grid_ms);
  fmt::print(
      "path ({}, {}, {}) -> ({}, {}, {}): {:.3f} m ({:.3f} m before shortcutting), "
      "{} cells expanded, planned in {:.2f} ms\n",
      start.x(), start.y(), start.z(), goal.x(), goal.y(), goal.z(), r.length_m, r.grid_length_m,
      r.expanded, p.plan_ms);
  for (const Eigen::Vector3d& v : r.path)
    fmt::print("  {:.3f} {:.3f} {:.3f}\n", v.x(), v.y(), v.z());
  fmt::print("{} waypoints, at most {} m apart\n", r.waypoints.size(), config.planner.spacing());
  return kExitOk;
}

}  // namespace

void RegisterPlanCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "plan a collision-free path through a scene's obstacles (3D A*) and print it");
  AddCommonOptions(cmd, options->common);
  cmd->add_option("--scene", options->scene, "MJCF scene with obstacle_* geoms and room numerics")
      ->required();
  AddStartGoalOptions(cmd);
  cmd->add_option("--resolution", "grid cell in m (planner.resolution)")->type_name("M");
  cmd->callback([options, exit_code, cmd] {
    *exit_code = RunGuarded("plan", [&] { return RunPlan(*options, *cmd); });
  });
}

}  // namespace airpilot
