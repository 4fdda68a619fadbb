// `airpilot fly`: --controller (+ --checkpoint) and its config (SetUpController, as eval) ->
// --target checked against the arena, or --mission's scene planned as `airpilot mission` plans
// it (PlanInScene, AimTaskAlongPlan) -> --out checked -> the link opened -> FlyBridge
// (mavlink/fly/): PX4's
// HEARTBEAT, telemetry intervals, a setpoint stream, OFFBOARD, arming if asked, the controller
// at the agent rate on the telemetry, the hold -> the leg's metrics under eval's names plus the
// link's statistics (--json: one object); --out: the flight as a results file (docs/hdf5.md),
// also when it stopped (a signal, a safety stop), marked with how it ended. Exit 0 when the leg was
// flown and the vehicle holds, 1 when the flight stopped (a refused command, a safety stop, a lost
// link, a signal), 2 for bad input, before anything is sent.
#include "experiments/cli/fly_command.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/output_lock.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/controller_setup.h"
#include "experiments/cli/flag_overrides.h"
#include "experiments/cli/stop_signals.h"
#include "experiments/config/toml_writer.h"
#include "experiments/results/json_writer.h"
#include "experiments/results/metrics_report.h"
#include "experiments/results/record_fields.h"
#include "experiments/results/results_file.h"
#include "experiments/results/statistics.h"
#include "experiments/run/evaluation.h"
#include "experiments/run/mission.h"
#include "experiments/sweep/run_inputs.h"
#include "experiments/sweep/stable_id.h"
#include "mavlink/fly/fly_bridge.h"
#include "mavlink/link.h"

namespace airpilot {
namespace {

struct FlyOptions {
  CommonOptions common;
  std::string link;
  std::string controller;
  std::string checkpoint;
  std::string mission;  // a scene: plan start -> goal and fly the waypoints
  std::string out;      // the flight as a results file
  std::vector<double> origin{0.0, 0.0, 0.0};
  double rate = 50.0;
  bool arm = false;
  bool land = false;
  bool sitl_reset = false;
  double telemetry_timeout = 0.5;
  double link_timeout = 3.0;
  double arm_timeout = 60.0;
};

// A bad-input message of the planner or a scene lookup, said of the flag that chose it.
[[noreturn]] void RethrowNamingTheFlag(const BadInputError& e, const std::string& scene) {
  std::string what = e.what();
  if (what.rfind("--scene ", 0) == 0) throw BadInputError("--mission" + what.substr(7));
  for (const char* end : {"start", "goal"}) {
    if (what.rfind(std::string("planner: ") + end + " ", 0) == 0) {
      throw BadInputError(std::string("--") + end + " (mission." + end + ") in --mission " + scene +
                          ": " + what.substr(9));
    }
  }
  throw BadInputError("--mission " + scene + ": " + what);
}

// What flew, how and where, beside the resolved config it was loaded into.
struct FlySetup {
  MissionConfig config;  // .run for --target; with [planner] and [mission] for --mission
  ControllerSetup controller;
  std::string scene_path;  // --mission's, resolved
  std::optional<ScenePlan> plan;
  TaskParams task;  // the env's, aimed along the plan for --mission
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
};

void SetUpFlight(const FlyOptions& o, const CLI::App& cmd, FlySetup& f) {
  FlagOverrides flags(cmd);
  const bool mission = !o.mission.empty();
  const bool target = cmd.count("--target") > 0;
  if (mission && target) {
    throw BadInputError("--target and --mission " + o.mission +
                        ": give one (a leg to a target, or a mission's planned path)");
  }
  if (!mission && !target) {
    throw BadInputError("--target x,y,z (m, ENU in the arena) or --mission SCENE is required");
  }
  if (!mission) {
    if (cmd.count("--start") > 0 || cmd.count("--goal") > 0) {
      throw BadInputError("--start and --goal go with --mission SCENE, not with --target");
    }
    // --target stands for evaluation.target, whose rules check it against the arena.
    flags.Add("--target", {"evaluation.target"});
    flags.AddDerived(flags.Named("--target"), "evaluation.targets=fixed");
    f.controller = SetUpController(o.common, o.controller, o.checkpoint, flags, f.config.run);
    f.task = f.config.run.env.task;
    f.target = Eigen::Vector3d(f.config.run.evaluation.target.data());
    return;
  }
  // As `airpilot mission`: the scene is model.path, --start / --goal mission.start / .goal.
  try {
    f.scene_path = ResolveScenePath(o.mission);
  } catch (const BadInputError& e) {
    RethrowNamingTheFlag(e, o.mission);
  }
  flags.AddDerived(flags.Named("--mission"), "model.path=" + config::QuoteTomlString(f.scene_path));
  flags.Add("--start", {"mission.start"});
  flags.Add("--goal", {"mission.goal"});
  f.controller = SetUpController(o.common, o.controller, o.checkpoint, flags, f.config.run,
                                 MissionSections(f.config));
  const MissionParams& m = f.config.mission;
  try {
    f.plan = PlanInScene(f.controller.model->model(), f.scene_path, f.config.planner,
                         Eigen::Vector3d(m.start.data()), Eigen::Vector3d(m.goal.data()));
  } catch (const BadInputError& e) {
    RethrowNamingTheFlag(e, o.mission);
  }
  const std::vector<Eigen::Vector3d>& waypoints = f.plan->plan.waypoints;
  if (waypoints.size() < 2)
    throw BadInputError("--mission " + o.mission + ": the plan has no waypoints");
  f.task = f.config.run.env.task;
  AimTaskAlongPlan(waypoints, f.plan->scene, m.time_limit, f.task);
  f.target = waypoints[1];
}

struct Latency {
  double median = std::nan(""), p99 = std::nan(""), max = std::nan("");
};

Latency LatencyOf(const std::vector<double>& latency_s) {
  std::vector<double> ms;
  for (double l : latency_s) ms.push_back(l * 1e3);
  return {stats::NearestRankQuantile(ms, 0.5), stats::NearestRankQuantile(ms, 0.99),
          stats::NearestRankQuantile(ms, 1.0)};
}

// The flight as a one-run results file (docs/hdf5.md): the run's legs under evaluation/, its
// flight from telemetry (with the planned path) as trajectories/leg_0 plus the setpoints sent, and
// /runs/<id>/flight: how it ended, the link and its statistics (and the mission's outcome).
void WriteFlightFile(const FlyOptions& o, const FlySetup& f, const mavlink::FlyReport& r,
                     const EvaluationSummary& summary, const mavlink::LinkStats& s,
                     const std::string& started_utc, double wall_s) {
  const std::string& config_toml = f.controller.config_toml;
  const RunInputs inputs =
      ReadRunInputs(f.config.run.env.model.path, f.config.run.env.model.folder);
  RunRecord record;
  // A flight is one event: its id hashes the config, the model files and when and where it flew.
  record.id = StableId(RunId(config_toml, inputs) + " fly " + o.link + " " + started_utc);
  record.inputs = inputs.Text();
  record.status = RunStatus::kComplete;  // its results are stored; flight/status says how it ended
  record.controller = o.controller;
  record.axes["source"] = "\"mavlink\"";  // apart from simulated runs in a report
  record.config_toml = config_toml;
  record.wall_s = wall_s;
  record.evaluation.legs = r.legs;
  record.evaluation.summary = summary;
  record.trajectories = {r.trajectory};
  record.trajectories.front().controller = o.controller;
  if (f.plan) record.trajectories.front().planned_path = f.plan->plan.path;
  record.trajectory_legs = {0};
  const ResultsHeader header = SingleRunHeader(
      StableId(record.id), "fly " + (o.mission.empty() ? std::string("--target") : o.mission),
      config_toml);
  WriteResultsFileAtomically(o.out, header, {record}, [&](h5::Group& root) {
    h5::Group run = root.OpenGroup("runs").OpenGroup(record.id);
    h5::Group leg = run.OpenGroup("trajectories").OpenGroup("leg_0");
    std::vector<double> sp;
    for (const Eigen::Vector4d& v : r.setpoints) sp.insert(sp.end(), {v[0], v[1], v[2], v[3]});
    leg.WriteDoubles("setpoint", sp, {r.setpoints.size(), 4},
                     r.position_setpoints ? "m, rad" : "m/s, rad",
                     "the setpoint sent on each sample, world ENU: position (px4-default) or "
                     "velocity, then the yaw; NaN where none was sent (the last sample)");
    h5::Group g = run.CreateGroup("flight");
    g.SetAttribute("status", std::string(r.completed ? "completed" : "stopped"));
    g.SetAttribute("stopped", r.stopped);
    g.SetAttribute("started_utc", started_utc);
    g.SetAttribute("link", o.link);
    g.SetAttribute("sysid", int64_t{r.sysid});
    g.SetAttribute("mode", r.mode);
    g.SetAttribute("setpoint_kind", std::string(r.position_setpoints ? "position" : "velocity"));
    g.SetAttribute("origin", fmt::format("{},{},{}", o.origin[0], o.origin[1], o.origin[2]));
    g.SetAttribute("rate_hz", o.rate);
    g.SetAttribute("packets", static_cast<int64_t>(s.parser.packets));
    g.SetAttribute("dropped", static_cast<int64_t>(s.parser.dropped()));
    for (int i = 0; i < static_cast<int>(mavlink::DropReason::kCount); ++i) {
      const auto reason = static_cast<mavlink::DropReason>(i);
      g.SetAttribute("dropped_" + std::string(mavlink::DropReasonName(reason)),
                     static_cast<int64_t>(s.parser.drop(reason)));
    }
    g.SetAttribute("crc_errors", static_cast<int64_t>(s.parser.drop(mavlink::DropReason::kBadCrc)));
    g.SetAttribute("datagrams_dropped", static_cast<int64_t>(s.datagrams_dropped));
    g.SetAttribute("frames_sent", static_cast<int64_t>(s.frames_sent));
    g.SetAttribute("send_failures", static_cast<int64_t>(s.send_failures));
    g.SetAttribute("heartbeats", static_cast<int64_t>(r.heartbeats));
    g.SetAttribute("telemetry", static_cast<int64_t>(r.telemetry));
    g.SetAttribute("mocap", static_cast<int64_t>(r.mocap));
    // What the leg metrics and the trajectory were taken from (FlyReport::mocap_samples).
    g.SetAttribute("metrics_source", r.MetricsSource());
    g.SetAttribute("mocap_samples", int64_t{r.mocap_samples});
    g.SetAttribute("setpoints_sent", static_cast<int64_t>(r.setpoints_sent));
    g.SetAttribute("commands_sent", static_cast<int64_t>(r.commands_sent));
    g.SetAttribute("control_steps", static_cast<int64_t>(r.latency_s.size()));
    const Latency l = LatencyOf(r.latency_s);
    g.SetAttribute("latency_ms_median", l.median);
    g.SetAttribute("latency_ms_p99", l.p99);
    g.SetAttribute("latency_ms_max", l.max);
    g.WriteDoubles("latency", r.latency_s, {r.latency_s.size()}, "s",
                   "per control step: LOCAL_POSITION_NED received -> its setpoint sent");
    if (f.plan) {
      g.SetAttribute("scene", o.mission);
      g.SetAttribute("reached_goal", int64_t{r.reached_goal});
      g.SetAttribute("time_s", r.time_s);
      g.SetAttribute("waypoints_sent", int64_t{r.waypoints_sent});
      g.SetAttribute("planned_length_m", f.plan->plan.length_m);
      std::vector<double> w;
      for (const Eigen::Vector3d& p : f.plan->plan.waypoints)
        w.insert(w.end(), {p.x(), p.y(), p.z()});
      g.WriteDoubles("waypoints", w, {f.plan->plan.waypoints.size(), 3}, "m",
                     "the mission's waypoints, world ENU, the start first");
    }
  });
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

int RunFly(const FlyOptions& o, const CLI::App& cmd) {
  const auto started = std::chrono::steady_clock::now();
  const std::string started_utc = UtcNow();
  std::optional<OutputLock> lock;  // one writer per output, checked before anything is sent
  if (!o.out.empty()) {
    try {
      lock.emplace(o.out, "fly");
      CheckNewOutputFile(o.out);
    } catch (const BadInputError& e) {
      throw BadInputError(std::string("--out ") + e.what());
    }
  }
  FlySetup f;
  SetUpFlight(o, cmd, f);
  const TaskParams& task = f.task;
  if (o.rate < task.agent_rate_hz) {
    throw BadInputError(fmt::format("--rate {}: below the agent rate (task.agent_rate_hz = {})",
                                    o.rate, task.agent_rate_hz));
  }
  std::unique_ptr<agents::Controller> controller = f.controller.factory();
  if (controller->action_mode() != task.action_mode) {
    throw BadInputError("controller '" + controller->name() + "' needs task.action_mode = " +
                        controller->action_mode() + ", the config has " + task.action_mode);
  }
  std::unique_ptr<mavlink::Link> link;
  try {
    link = mavlink::OpenLink(mavlink::ParseLinkUrl(o.link));
  } catch (const mavlink::LinkUrlError& e) {
    throw BadInputError(std::string("--link: ") + e.what());
  } catch (const mavlink::LinkError& e) {
    throw BadInputError(std::string("--link: ") + e.what());
  }

  mavlink::FlyParams p;
  p.task = task;
  p.target = f.target;
  if (f.plan) {
    p.waypoints = f.plan->plan.waypoints;
    p.setpoint_mode = f.config.mission.setpoint_mode();
    p.acceptance_radius = f.config.mission.acceptance_radius;
  }
  p.origin = Eigen::Vector3d(o.origin[0], o.origin[1], o.origin[2]);
  p.stream_hz = o.rate;
  p.arm = o.arm;
  p.land = o.land;
  p.sitl_reset = o.sitl_reset;
  p.telemetry_timeout_s = o.telemetry_timeout;
  p.link_timeout_s = o.link_timeout;
  p.arm_timeout_s = o.arm_timeout;
  StopToken stop;
  const StopOnSignals signals(stop);  // also while the file is written: it is never cut short
  mavlink::FlyBridge bridge(p, *link, *controller, stop, [](const std::string& line) {
    fmt::print(stderr, "fly: {}\n", line);
    std::fflush(stderr);
  });
  const mavlink::FlyReport r = bridge.Run();

  EvaluationSummary summary = Summarise(r.legs, {});
  summary.mean_return = std::nan("");  // no reward is computed off the simulator
  const mavlink::LinkStats& s = link->stats();
  const Latency latency = LatencyOf(r.latency_s);
  if (!o.out.empty()) {
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    WriteFlightFile(o, f, r, summary, s, started_utc, wall_s);
    fmt::print(stderr, "fly: the flight ({}, {} samples) -> {}\n",
               r.completed ? "completed" : "stopped", r.trajectory.samples.size(), o.out);
  }
  if (o.common.json) {
    JsonWriter j;
    j.BeginObject()
        .Value("controller", o.controller)
        .Value("link", o.link)
        .Value("sysid", r.sysid)
        .Value("completed", r.completed)
        .Value("stopped", r.stopped)
        .Value("mode", r.mode)
        .Vector3("target", p.target);
    if (f.plan) {
      j.BeginObject("mission")
          .Value("scene", f.scene_path)
          .Value("setpoints", f.config.mission.setpoints)
          .Vector3("start", Eigen::Vector3d(f.config.mission.start.data()))
          .Vector3("goal", Eigen::Vector3d(f.config.mission.goal.data()))
          .Value("reached_goal", r.reached_goal)
          .Value("time_s", r.time_s)
          .Value("length_m", f.plan->plan.length_m)
          .Value("waypoints", static_cast<int>(f.plan->plan.waypoints.size()))
          .Value("setpoints_sent", r.waypoints_sent)
          .Value("samples", static_cast<int>(r.trajectory.samples.size()))
          .EndObject();
    }
    WriteFields(j, SummaryFields(), summary);
    j.Value("wall_s", r.wall_s)
        .Value("metrics_source", r.MetricsSource())
        .Value("mocap_samples", r.mocap_samples)
        .BeginArray("per_leg");
    for (const LegMetrics& leg : r.legs) {
      j.BeginObject();
      WriteFields(j, LegFields(), leg);
      j.EndObject();
    }
    j.EndArray()
        .BeginObject("link_stats")
        .Value("packets", static_cast<long>(s.parser.packets))
        .Value("dropped", static_cast<long>(s.parser.dropped()));
    j.BeginObject("dropped_by_reason");
    for (int i = 0; i < static_cast<int>(mavlink::DropReason::kCount); ++i) {
      const auto reason = static_cast<mavlink::DropReason>(i);
      j.Value(std::string(mavlink::DropReasonName(reason)).c_str(),
              static_cast<long>(s.parser.drop(reason)));
    }
    j.EndObject()
        .Value("crc_errors", static_cast<long>(s.parser.drop(mavlink::DropReason::kBadCrc)))
        .Value("datagrams_dropped", static_cast<long>(s.datagrams_dropped))
        .Value("frames_sent", static_cast<long>(s.frames_sent))
        .Value("send_failures", static_cast<long>(s.send_failures))
        .Value("heartbeats", static_cast<long>(r.heartbeats))
        .Value("telemetry", static_cast<long>(r.telemetry))
        .Value("mocap", static_cast<long>(r.mocap))
        .Value("setpoints_sent", static_cast<long>(r.setpoints_sent))
        .Value("commands_sent", static_cast<long>(r.commands_sent))
        .Value("control_steps", static_cast<long>(r.latency_s.size()))
        .Value("latency_ms_median", latency.median)
        .Value("latency_ms_p99", latency.p99)
        .Value("latency_ms_max", latency.max)
        .EndObject()
        .EndObject();
    fmt::print("{}\n", j.str());
  } else {
    if (!r.legs.empty()) fmt::print("{}mean: {}\n", LegTable(r.legs), SummaryLine(summary));
    if (f.plan) {
      fmt::print("mission {}: {} after {:.2f} s, {} of {} waypoints sent\n", f.scene_path,
                 r.reached_goal ? "settled at the goal" : "did NOT reach the goal", r.time_s,
                 r.waypoints_sent, f.plan->plan.waypoints.size() - 1);
    }
    fmt::print("link: {} packets ({} dropped, {} CRC errors), {} frames sent, {} setpoints\n",
               s.parser.packets, s.parser.dropped(), s.parser.drop(mavlink::DropReason::kBadCrc),
               s.frames_sent, r.setpoints_sent);
  }
  if (!r.completed) {
    fmt::print(stderr, "fly: the flight stopped: {}\n", r.stopped);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void RegisterFlyCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<FlyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "fly", "fly a controller on a PX4 vehicle in OFFBOARD over MAVLink (docs/mavlink.md)");
  AddCommonOptions(cmd, options->common);
  AddControllerOptions(cmd, options->controller, options->checkpoint);
  cmd->add_option("--link", options->link,
                  "udpin://[HOST]:PORT (PX4 SITL's offboard link: udpin://:14540), "
                  "udp://HOST:PORT or serial:///dev/PATH:BAUD")
      ->required();
  cmd->add_option("--target",
                  "the leg's target x,y,z in m (ENU in the arena, inside task.arena_*; "
                  "evaluation.target)")
      ->delimiter(',')
      ->expected(3)
      ->type_name("FLOAT");
  cmd->add_option("--mission", options->mission,
                  "a scene (models/scenes/*.xml): plan --start -> --goal with the gym's 3D A* and "
                  "fly the waypoints leg by leg, as `airpilot mission` does (instead of --target)")
      ->check(NonEmptyPath());
  AddStartGoalOptions(cmd);
  cmd->add_option("--out", options->out,
                  "write the flight (states, setpoints, gains, legs, link statistics) as a results "
                  "file, for airpilot render and report (docs/hdf5.md); also when it stops")
      ->check(NonEmptyPath());
  cmd->add_option("--origin", options->origin,
                  "where the vehicle's local frame's origin (PX4's EKF origin) lies in the arena, "
                  "x,y,z in m ENU (default 0,0,0; `airpilot sitl` prints its home)")
      ->delimiter(',')
      ->expected(3)
      ->check(FiniteRange(-1e6, 1e6));
  cmd->add_option("--rate", options->rate,
                  "Hz of the setpoint stream outside the controller and of the telemetry asked "
                  "for (default 50; at least task.agent_rate_hz, at which the controller runs)")
      ->check(FiniteRange(2, 1000));
  cmd->add_flag("--arm", options->arm, "arm the vehicle (else wait for a pilot to arm it)");
  cmd->add_flag("--land", options->land, "end in AUTO.LAND instead of AUTO.LOITER (Hold)");
  cmd->add_flag("--sitl-reset", options->sitl_reset,
                "airpilot sitl only (the gym's extension): put the drone at task.start, at rest, "
                "before the leg");
  cmd->add_option("--telemetry-timeout", options->telemetry_timeout,
                  "s without LOCAL_POSITION_NED or ATTITUDE that stop the flight (default 0.5)")
      ->check(FiniteRange(0.01, 60));
  cmd->add_option("--link-timeout", options->link_timeout,
                  "s without the vehicle's HEARTBEAT that end the flight (default 3)")
      ->check(FiniteRange(0.1, 600));
  cmd->add_option("--arm-timeout", options->arm_timeout,
                  "s to wait for a pilot to arm, without --arm (default 60)")
      ->check(FiniteRange(0.1, 3600));
  cmd->callback([options, exit_code, cmd] {
    *exit_code = RunGuarded("fly", [&] { return RunFly(*options, *cmd); });
  });
}

}  // namespace airpilot
