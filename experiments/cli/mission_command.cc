// `airpilot mission`: scene + start + goal + a controller (or a trained checkpoint) -> the plan
// (nothing is flown unless it succeeds) -> the waypoints flown in the scene -> collisions,
// path-following error and time, as text or one JSON object.
#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>

#include "common/errors.h"
#include "common/output_lock.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/flag_overrides.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/controllers.h"
#include "experiments/config/param_format.h"
#include "experiments/config/toml_writer.h"
#include "experiments/results/json_writer.h"
#include "experiments/results/metrics_report.h"
#include "experiments/results/record_fields.h"
#include "experiments/results/results_file.h"
#include "experiments/run/baselines.h"
#include "experiments/run/mission.h"
#include "experiments/run/policy_baselines.h"
#include "experiments/run/training.h"
#include "experiments/sweep/run_inputs.h"
#include "experiments/sweep/stable_id.h"
#include "experiments/sweep/sweep.h"

namespace airpilot {
namespace {

// --start, --goal and --seed stand for mission.start, mission.goal and mission.seed, --scene for
// model.path, --controller for run.controller (flag_overrides.h): the flight's stored config
// names everything that flew it.
struct MissionOptions {
  CommonOptions common;
  std::string scene;
  std::string controller;  // required: a mission flies what the user chose, never a default
  std::string checkpoint;
  std::string out;  // HDF5 file of the flight, for `airpilot render`
};

// The flight as a one-run results file: the run's trajectory (with the planned path) under
// /runs/<id>/trajectories/leg_0, the mission's outcome as attributes of /runs/<id>/mission.
void WriteMissionFile(const std::string& out, const std::string& config_toml,
                      const MissionOptions& o, const MissionConfig& config, const ScenePlan& plan,
                      const MissionResult& r, double wall_s) {
  RunRecord record;
  // Start, goal, seed and controller are in the config; the scene's bytes in the inputs.
  const RunInputs inputs = ReadRunInputs(config.run.env.model);
  record.id = RunId(config_toml, inputs);
  record.inputs = inputs.Text();
  record.status = RunStatus::kComplete;
  record.controller = o.controller;
  record.seed = config.mission.seed;
  record.config_toml = config_toml;
  record.wall_s = wall_s;
  // Its waypoint legs as a run's evaluation legs, so that `airpilot report` reads a mission (and
  // compares it with `airpilot fly --mission`'s flight of it).
  record.evaluation.legs = r.legs;
  record.evaluation.summary = Summarise(r.legs, {});
  record.trajectories = {r.trajectory};
  record.trajectory_legs = {0};
  const ResultsHeader header =
      SingleRunHeader(StableId(record.id), "mission " + o.scene, config_toml);
  WriteResultsFileAtomically(out, header, {record}, [&](h5::Group& root) {
    h5::Group m = root.OpenGroup("runs").OpenGroup(record.id).CreateGroup("mission");
    m.SetAttribute("scene", o.scene);
    m.SetAttribute("reached_goal", int64_t{r.reached_goal});
    m.SetAttribute("time_s", r.time_s);
    m.SetAttribute("flight_s", r.flight_s);
    m.SetAttribute("collisions", int64_t{r.obstacle_contacts});
    m.SetAttribute("obstacles_touched", fmt::format("{}", fmt::join(r.obstacles_touched, ",")));
    m.SetAttribute("crashed", int64_t{r.crashed});
    m.SetAttribute("diverged", int64_t{r.diverged});
    m.SetAttribute("mean_path_error_m", r.mean_path_error_m);
    m.SetAttribute("max_path_error_m", r.max_path_error_m);
    m.SetAttribute("flown_m", r.flown_m);
    m.SetAttribute("planned_length_m", plan.plan.length_m);
    m.SetAttribute("plan_ms", plan.plan_ms);
  });
}

// What the mission flies, as its config and flags give it: the resolved config, its sections
// (bound to `config`, which is why the struct is neither copied nor moved) and the trained policy
// when the controller flies one.
struct MissionSetup {
  MissionConfig config;
  std::vector<config::Section> sections;
  std::shared_ptr<ModelCache> cache = std::make_shared<ModelCache>();
  LoadedPolicy loaded;

  MissionSetup() = default;
  MissionSetup(const MissionSetup&) = delete;
  MissionSetup& operator=(const MissionSetup&) = delete;
};

// The flags as config keys (so that the flight's stored config names everything that flew it),
// the policy's checkpoint when the controller needs one, and the config: the user's, or else
// the policy's own training config, so that observations and actions mean what they meant.
void LoadMissionSetup(const MissionOptions& o, const CLI::App& cmd, const std::string& scene_path,
                      MissionSetup& setup) {
  FlagOverrides flags(cmd);
  flags.AddDerived(flags.Named("--scene"), "model.path=" + config::QuoteTomlString(scene_path));
  flags.AddDerived("--controller " + o.controller, "run.controller=" + o.controller);
  const ControllerInfo& info = FindController(o.controller);
  if (info.needs_policy) {
    if (o.checkpoint.empty()) {
      throw BadInputError("--controller " + o.controller + " needs --checkpoint FILE");
    }
    setup.loaded = LoadPolicy(o.checkpoint);
  } else {
    flags.AddDerived("--controller " + o.controller, "task.action_mode=" + info.action_mode);
  }
  flags.Add("--start", {"mission.start"});
  flags.Add("--goal", {"mission.goal"});
  flags.Add("--seed", {"mission.seed"});
  setup.sections = MissionSections(setup.config, setup.cache);
  if (o.common.config.empty() && !setup.loaded.config_toml.empty()) {
    config::LoadConfigText(setup.loaded.config_toml, o.checkpoint, o.common.sets, setup.sections,
                           {}, flags.list());
  } else {
    config::LoadConfig(o.common.config, o.common.sets, setup.sections, {}, flags.list());
  }
}

// The controller the user named: the trained policy's, or a baseline built (and tuned) for the
// mission's model and config.
std::unique_ptr<agents::Controller> MakeMissionController(
    const MissionOptions& o, const MissionSetup& setup,
    const std::shared_ptr<const QuadrotorModel>& model) {
  const MissionConfig& config = setup.config;
  const ControllerFactory factory =
      setup.loaded.policy ? MakePolicyBaseline(o.controller, setup.loaded.policy, config.run, model)
                          : MakeBaseline(o.controller, model, config.run.env, config.run.baselines);
  return factory();
}

void PrintMissionJson(const std::string& scene_path, const MissionOptions& o,
                      const MissionConfig& config, const ScenePlan& plan, const MissionResult& r) {
  JsonWriter j;
  j.BeginObject()
      .Value("scene", scene_path)
      .Value("controller", o.controller)
      .Value("setpoints", config.mission.setpoints)
      .Vector3("start", Eigen::Vector3d(config.mission.start.data()))
      .Vector3("goal", Eigen::Vector3d(config.mission.goal.data()))
      .Value("reached_goal", r.reached_goal)
      .Value("time_s", r.time_s)
      .Value("flight_s", r.flight_s)
      .Value("collisions", r.obstacle_contacts)
      .BeginArray("obstacles_touched");
  for (const std::string& name : r.obstacles_touched) j.Value(nullptr, name);
  j.EndArray()
      .Value("crashed", r.crashed)
      .Value("out_of_bounds", r.out_of_bounds)
      .Value("diverged", r.diverged)
      .Value("mean_path_error_m", r.mean_path_error_m)
      .Value("max_path_error_m", r.max_path_error_m)
      .Value("flown_m", r.flown_m)
      .Value("length_m", plan.plan.length_m)
      .Value("plan_ms", plan.plan_ms)
      .Value("expanded", static_cast<long>(plan.plan.expanded))
      .Value("waypoints", static_cast<int>(plan.plan.waypoints.size()))
      .Value("setpoints_sent", r.setpoints_sent)
      .Value("samples", static_cast<int>(r.trajectory.samples.size()))
      .BeginArray("per_leg");
  for (const LegMetrics& leg : r.legs) {
    j.BeginObject();
    WriteFields(j, LegFields(), leg);
    j.EndObject();
  }
  j.EndArray().EndObject();
  fmt::print("{}\n", j.str());
}

void PrintMissionText(const std::string& scene_path, const MissionOptions& o,
                      const MissionConfig& config, const ScenePlan& plan, const MissionResult& r) {
  fmt::print("planned {:.2f} m through {} obstacles of {} in {:.1f} ms ({} waypoints)\n",
             plan.plan.length_m, plan.scene.shapes.size(), scene_path, plan.plan_ms,
             plan.plan.waypoints.size());
  fmt::print(
      "{} flew it ({} setpoints): {} after {:.2f} s; {} collision(s){}{}{}; path error "
      "mean {:.3f} m, max {:.3f} m; flown {:.2f} m\n",
      o.controller, config.mission.setpoints,
      r.reached_goal ? "settled at the goal" : "did NOT reach the goal", r.time_s,
      r.obstacle_contacts,
      r.obstacles_touched.empty()
          ? ""
          : " with " + fmt::format("{}", fmt::join(r.obstacles_touched, ", ")),
      r.crashed ? ", crashed" : "", r.diverged ? ", the physics DIVERGED" : "", r.mean_path_error_m,
      r.max_path_error_m, r.flown_m);
}

int RunMission(const MissionOptions& o, const CLI::App& cmd) {
  const auto started = std::chrono::steady_clock::now();
  const std::string path = ResolveScenePath(o.scene);
  std::optional<OutputLock> lock;  // one writer per output
  if (!o.out.empty()) {
    lock.emplace(o.out, "mission");
    CheckNewOutputFile(o.out);  // before anything is flown
  }
  MissionSetup setup;
  LoadMissionSetup(o, cmd, path, setup);
  const MissionConfig& config = setup.config;
  const std::shared_ptr<const QuadrotorModel> model = LoadModel(config.run.env, setup.cache);
  const Eigen::Vector3d start(config.mission.start.data()), goal(config.mission.goal.data());
  // Planned before any controller is built or tuned: bad input stops here, nothing flown.
  const ScenePlan plan = PlanInScene(model->model(), path, config.planner, start, goal);
  const std::unique_ptr<agents::Controller> controller = MakeMissionController(o, setup, model);
  MissionResult r = FlyMission(model, config.run.env, config.mission, plan.scene, plan.plan,
                               *controller, static_cast<uint64_t>(config.mission.seed));
  r.trajectory.controller = o.controller;  // tuned-pid flies a controller named fixed-pid
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!o.out.empty()) {
    WriteMissionFile(o.out, config::ToToml(setup.sections), o, config, plan, r, wall_s);
  }
  if (o.common.json) {
    PrintMissionJson(path, o, config, plan, r);
  } else {
    PrintMissionText(path, o, config, plan, r);
  }
  return kExitOk;
}

}  // namespace

void RegisterMissionCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<MissionOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mission", "plan a path through a scene and fly its waypoints with a controller");
  AddCommonOptions(cmd, options->common);
  cmd->add_option("--scene", options->scene,
                  "MJCF scene with the Clover, obstacle_* geoms and "
                  "room numerics (models/scenes/*.xml)")
      ->required();
  AddStartGoalOptions(cmd);
  AddControllerOptions(cmd, options->controller, options->checkpoint);
  cmd->get_option("--controller")->required();
  cmd->add_option("--seed", "env seed: sensor noise, wind, randomisation (mission.seed)")
      ->type_name("S");
  cmd->add_option("--out", options->out,
                  "write the flight (with the planned path) to this HDF5 file, for airpilot render")
      ->check(NonEmptyPath());
  cmd->callback([options, exit_code, cmd] {
    *exit_code = RunGuarded("mission", [&] { return RunMission(*options, *cmd); });
  });
}

}  // namespace airpilot
