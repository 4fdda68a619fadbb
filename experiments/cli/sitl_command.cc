// `airpilot sitl`: config -> the drone (MuJoCo, cascade, disturbances) standing on the floor
// under task.start -> SitlVehicle (PX4 v1.14's MAVLink behaviour, mavlink/) on one link ->
// in real time (--speed F: F x) or --lockstep (one agent period per setpoint received) until
// --duration or SIGINT / SIGTERM -> a summary (--json: one object).
// First version (issue 25 §3, docs/mavlink.md): one link, no --gcs link yet; the streams tick at
// the agent rate. COMMAND_LONG 31010 (MAV_CMD_USER_1) resets the drone (SitlVehicle).
#include <fmt/format.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "common/errors.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/stop_signals.h"
#include "experiments/config/env_setup.h"
#include "experiments/results/json_writer.h"
#include "mavlink/link.h"
#include "mavlink/sitl/sitl_vehicle.h"
#include "mavlink/udp_link.h"

namespace airpilot {
namespace {

struct SitlOptions {
  CommonOptions common;
  std::string link = "udpin://:14540";
  double speed = 1.0;
  bool lockstep = false;
  double duration = 0;  // simulated seconds; 0: until a signal
};

// How high the drone's body frame stands when it rests on the floor: the lowest point of its
// colliding geoms (boxes, spheres, capsules and cylinders along z; others by their bounding
// sphere).
double RestHeight(const QuadrotorModel& q) {
  const mjModel* m = q.model();
  double lowest = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != q.ids().body ||
        (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0)) {
      continue;
    }
    const mjtNum* size = m->geom_size + 3 * g;
    double half = m->geom_rbound[g];
    switch (m->geom_type[g]) {
      case mjGEOM_BOX:
        half = size[2];
        break;
      case mjGEOM_SPHERE:
        half = size[0];
        break;
      case mjGEOM_CAPSULE:
        half = size[1] + size[0];
        break;
      case mjGEOM_CYLINDER:
        half = size[1];
        break;
      default:
        break;
    }
    lowest = std::min(lowest, m->geom_pos[3 * g + 2] - half);
  }
  return -lowest;
}

int RunSitl(const SitlOptions& o) {
  if (!(o.speed > 0) || !std::isfinite(o.speed)) {
    throw BadInputError(fmt::format("--speed {}: must be a finite number > 0", o.speed));
  }
  if (!(o.duration >= 0) || !std::isfinite(o.duration)) {
    throw BadInputError(fmt::format("--duration {}: must be a finite number >= 0", o.duration));
  }
  const EnvConfig config = LoadEnvConfig(o.common.config, o.common.sets);
  mavlink::LinkUrl url;
  std::unique_ptr<mavlink::Link> link;
  try {
    url = mavlink::ParseLinkUrl(o.link);
    link = mavlink::OpenLink(url);
  } catch (const mavlink::LinkUrlError& e) {
    throw BadInputError(std::string("--link: ") + e.what());
  } catch (const mavlink::LinkError& e) {
    throw BadInputError(std::string("--link: ") + e.what());
  }
  const auto model = LoadModel(config);
  auto drone = std::make_unique<Drone>(model, config.model, config.cascade, config.disturbances,
                                       config.task.agent_rate_hz);
  drone->Seed(static_cast<uint64_t>(config.vec_env.seed));
  Rng rng(static_cast<uint64_t>(config.vec_env.seed));
  const Eigen::Vector3d home(config.task.start[0], config.task.start[1], RestHeight(*model));
  drone->Reset(home, rng);
  mavlink::SitlVehicle vehicle(std::move(drone), mavlink::Px4Endpoint::Params{}, home,
                               static_cast<uint64_t>(config.vec_env.seed));

  std::string where = url.text;
  if (auto* udp = dynamic_cast<mavlink::UdpLink*>(link.get());
      udp && url.kind == mavlink::LinkUrl::Kind::kUdpIn) {
    where = fmt::format("udpin://{}:{}", url.host, udp->local_port());
  }
  // The line a client waits for (stderr, so that --json's stdout stays one object).
  // Home (the local frame's origin) in the arena's ENU: `airpilot fly --origin` takes it.
  fmt::print(stderr, "sitl: a PX4 quadrotor (sysid 1) on {}{}, home {},{},{} (ENU m)\n", where,
             o.lockstep ? ", lockstep" : fmt::format(", {} x real time", o.speed), home.x(),
             home.y(), home.z());
  std::fflush(stderr);

  StopToken stop;
  const StopOnSignals signals(stop);
  std::vector<mavlink::Frame> out;
  auto flush = [&] {
    for (const mavlink::Frame& f : out) link->Send(f.span());
    out.clear();
  };
  uint64_t steps = 0, received = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  mavlink::Packet p;
  vehicle.Step(&out);  // t = 0: the first heartbeat and streams
  ++steps;
  flush();
  while (!stop.requested() && (o.duration <= 0 || vehicle.time() < o.duration - 1e-9)) {
    if (o.lockstep) {
      if (!link->Receive(&p, std::chrono::milliseconds(100))) continue;
      ++received;
      vehicle.Handle(p, &out);
      // Time stands still between setpoints, so the 1 Hz HEARTBEAT would never reach a client
      // that waits for one before it streams (MAVSDK, `airpilot fly`): each HEARTBEAT received
      // is answered with one.
      if (p.msgid == mavlink::Heartbeat::kId) vehicle.SendNow(mavlink::Heartbeat::kId, &out);
      flush();
      if (p.msgid == mavlink::SetPositionTargetLocalNed::kId) {
        vehicle.Step(&out);
        ++steps;
        flush();
      }
      continue;
    }
    // Real time: packets until the next step is due, then the step.
    const double due = vehicle.time() / o.speed;
    for (;;) {
      const double left = due - elapsed();
      const auto wait =
          std::chrono::milliseconds(left > 0 ? static_cast<int64_t>(std::ceil(left * 1000)) : 0);
      if (!link->Receive(&p, wait)) break;
      ++received;
      vehicle.Handle(p, &out);
      flush();
      if (stop.requested()) break;
    }
    if (stop.requested()) break;
    vehicle.Step(&out);
    ++steps;
    flush();
  }
  const mavlink::LinkStats& s = link->stats();
  const double wall = elapsed();
  if (o.common.json) {
    JsonWriter j;
    j.BeginObject()
        .Value("link", where)
        .Value("sim_time_s", vehicle.time())
        .Value("wall_time_s", wall)
        .Value("steps", static_cast<long>(steps))
        .Value("packets_received", static_cast<long>(received))
        .Value("packets_dropped", static_cast<long>(s.parser.dropped()))
        .Value("frames_sent", static_cast<long>(s.frames_sent))
        .Value("send_failures", static_cast<long>(s.send_failures))
        .Value("armed", vehicle.endpoint().armed())
        .Value("mode", mavlink::Px4ModeName(vehicle.endpoint().mode()))
        .EndObject();
    fmt::print("{}\n", j.str());
  } else {
    fmt::print(
        "sitl: {:.2f} s simulated in {:.2f} s; {} packets in ({} dropped), {} frames out; {} "
        "{}\n",
        vehicle.time(), wall, received, s.parser.dropped(), s.frames_sent,
        vehicle.endpoint().armed() ? "armed" : "disarmed",
        mavlink::Px4ModeName(vehicle.endpoint().mode()));
  }
  return kExitOk;
}

}  // namespace

void RegisterSitlCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<SitlOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sitl", "run the drone as a PX4 v1.14 vehicle over MAVLink (first version: docs/mavlink.md)");
  AddCommonOptions(cmd, options->common);
  cmd->add_option("--link", options->link,
                  "udpin://[HOST]:PORT (default udpin://:14540), udp://HOST:PORT or "
                  "serial:///dev/PATH:BAUD");
  cmd->add_option("--speed", options->speed, "F x real time (default 1)")->type_name("F");
  cmd->add_flag("--lockstep", options->lockstep,
                "advance one agent period per setpoint received (the gym's extension)");
  cmd->add_option("--duration", options->duration, "simulated seconds (default: until SIGINT)")
      ->type_name("S");
  cmd->callback(
      [options, exit_code] { *exit_code = RunGuarded("sitl", [&] { return RunSitl(*options); }); });
}

}  // namespace airpilot
