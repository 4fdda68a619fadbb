// `airpilot fly`: --controller (+ --checkpoint) and its config (SetUpController, as eval) ->
// --target checked against the arena -> the link opened -> FlyBridge (mavlink/fly/): PX4's
// HEARTBEAT, telemetry intervals, a setpoint stream, OFFBOARD, arming if asked, the controller
// at the agent rate on the telemetry, the hold -> the leg's metrics under eval's names plus the
// link's statistics (--json: one object). Exit 0 when the leg was flown and the vehicle holds, 1
// when the flight stopped (a refused command, a safety stop, a lost link, a signal), 2 for bad
// input, before anything is sent.
#include "experiments/cli/fly_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "common/errors.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/controller_setup.h"
#include "experiments/cli/flag_overrides.h"
#include "experiments/cli/stop_signals.h"
#include "experiments/results/json_writer.h"
#include "experiments/results/metrics_report.h"
#include "experiments/results/record_fields.h"
#include "experiments/run/evaluation.h"
#include "mavlink/fly/fly_bridge.h"
#include "mavlink/link.h"

namespace airpilot {
namespace {

struct FlyOptions {
  CommonOptions common;
  std::string link;
  std::string controller;
  std::string checkpoint;
  std::vector<double> origin{0.0, 0.0, 0.0};
  double rate = 50.0;
  bool arm = false;
  bool land = false;
  bool sitl_reset = false;
  double telemetry_timeout = 0.5;
  double link_timeout = 3.0;
  double arm_timeout = 60.0;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - 1);
  return v[q <= 0 ? 0 : i];
}

int RunFly(const FlyOptions& o, const CLI::App& cmd) {
  FlagOverrides flags(cmd);
  // --target stands for evaluation.target, whose rules check it against the arena.
  if (!flags.Add("--target", {"evaluation.target"})) {
    throw BadInputError("--target x,y,z is required (m, ENU in the arena)");
  }
  flags.AddDerived(flags.Named("--target"), "evaluation.targets=fixed");
  RunConfig config;
  const ControllerSetup setup =
      SetUpController(o.common, o.controller, o.checkpoint, flags, config);
  const TaskParams& task = config.env.task;
  if (o.rate < task.agent_rate_hz) {
    throw BadInputError(fmt::format("--rate {}: below the agent rate (task.agent_rate_hz = {})",
                                    o.rate, task.agent_rate_hz));
  }
  std::unique_ptr<agents::Controller> controller = setup.factory();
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
  p.target = Eigen::Vector3d(config.evaluation.target.data());
  p.origin = Eigen::Vector3d(o.origin[0], o.origin[1], o.origin[2]);
  p.stream_hz = o.rate;
  p.arm = o.arm;
  p.land = o.land;
  p.sitl_reset = o.sitl_reset;
  p.telemetry_timeout_s = o.telemetry_timeout;
  p.link_timeout_s = o.link_timeout;
  p.arm_timeout_s = o.arm_timeout;
  StopToken stop;
  const StopOnSignals signals(stop);
  mavlink::FlyBridge bridge(p, *link, *controller, stop, [](const std::string& line) {
    fmt::print(stderr, "fly: {}\n", line);
    std::fflush(stderr);
  });
  const mavlink::FlyReport r = bridge.Run();

  EvaluationSummary summary = Summarise(r.legs, {});
  summary.mean_return = std::nan("");  // no reward is computed off the simulator
  const mavlink::LinkStats& s = link->stats();
  std::vector<double> latency_ms;
  for (double l : r.latency_s) latency_ms.push_back(l * 1e3);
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
    WriteFields(j, SummaryFields(), summary);
    j.Value("wall_s", r.wall_s).BeginArray("per_leg");
    for (const LegMetrics& leg : r.legs) {
      j.BeginObject();
      WriteFields(j, LegFields(), leg);
      j.EndObject();
    }
    j.EndArray()
        .BeginObject("link_stats")
        .Value("packets", static_cast<long>(s.parser.packets))
        .Value("dropped", static_cast<long>(s.parser.dropped()))
        .Value("crc_errors", static_cast<long>(s.parser.drop(mavlink::DropReason::kBadCrc)))
        .Value("datagrams_dropped", static_cast<long>(s.datagrams_dropped))
        .Value("frames_sent", static_cast<long>(s.frames_sent))
        .Value("send_failures", static_cast<long>(s.send_failures))
        .Value("heartbeats", static_cast<long>(r.heartbeats))
        .Value("telemetry", static_cast<long>(r.telemetry))
        .Value("setpoints_sent", static_cast<long>(r.setpoints_sent))
        .Value("commands_sent", static_cast<long>(r.commands_sent))
        .Value("control_steps", static_cast<long>(latency_ms.size()))
        .Value("latency_ms_median", Quantile(latency_ms, 0.5))
        .Value("latency_ms_p99", Quantile(latency_ms, 0.99))
        .Value("latency_ms_max", Quantile(latency_ms, 1.0))
        .EndObject()
        .EndObject();
    fmt::print("{}\n", j.str());
  } else {
    if (!r.legs.empty()) fmt::print("{}mean: {}\n", LegTable(r.legs), SummaryLine(summary));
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
