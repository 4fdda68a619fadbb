// `airpilot sitl`: config -> the drone (MuJoCo, cascade, disturbances) standing on the floor
// under task.start -> SitlVehicle (PX4 v1.14's MAVLink behaviour, mavlink/) on --link (PX4's
// onboard link) and, with --gcs, a second link as PX4 SITL's for QGroundControl -> in real time
// (--speed F: F x, paced physics step by physics step, so each stream's messages leave at their
// own rate) or --lockstep (one agent period per setpoint received on --link, its messages those
// of its physics steps) until --duration or SIGINT / SIGTERM -> a summary (--json: one object,
// with the setpoints' arrival intervals and the CPU time). COMMAND_LONG 31010 (MAV_CMD_USER_1)
// resets the drone (SitlVehicle). docs/mavlink.md.
#include <fmt/format.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <utility>

#include "common/errors.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/stop_signals.h"
#include "experiments/config/env_setup.h"
#include "experiments/results/json_writer.h"
#include "experiments/results/statistics.h"
#include "mavlink/link.h"
#include "mavlink/sitl/sitl_vehicle.h"
#include "mavlink/udp_link.h"

namespace airpilot {
namespace {

struct SitlOptions {
  CommonOptions common;
  std::string link = "udpin://:14540";
  std::string gcs;  // "": no second link
  double speed = 1.0;
  bool lockstep = false;
  bool mocap = false;   // ODOMETRY (MOCAP) of the true state after every physics step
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
  // [0]: --link (PX4's onboard link, the one lockstep steps on), [1]: --gcs.
  std::vector<std::unique_ptr<mavlink::Link>> links;
  std::vector<std::string> where;
  for (const auto& [flag, text] : {std::pair{"--link", o.link}, std::pair{"--gcs", o.gcs}}) {
    if (text.empty()) continue;
    try {
      const mavlink::LinkUrl url = mavlink::ParseLinkUrl(text);
      links.push_back(mavlink::OpenLink(url));
      where.push_back(url.text);
      if (auto* udp = dynamic_cast<mavlink::UdpLink*>(links.back().get());
          udp && url.kind == mavlink::LinkUrl::Kind::kUdpIn) {
        where.back() = fmt::format("udpin://{}:{}", url.host, udp->local_port());
      }
    } catch (const mavlink::LinkUrlError& e) {
      throw BadInputError(std::string(flag) + ": " + e.what());
    } catch (const mavlink::LinkError& e) {
      throw BadInputError(std::string(flag) + ": " + e.what());
    }
  }
  const auto model = LoadModel(config);
  auto drone =
      mavlink::SitlVehicle::MakeDrone(model, config.model, config.cascade, config.disturbances);
  drone->Seed(static_cast<uint64_t>(config.vec_env.seed));
  Rng rng(static_cast<uint64_t>(config.vec_env.seed));
  const Eigen::Vector3d home(config.task.start[0], config.task.start[1], RestHeight(*model));
  drone->Reset(home, rng);
  mavlink::SitlVehicle vehicle(std::move(drone), mavlink::Px4Endpoint::Params{}, home,
                               config.task.agent_rate_hz,
                               static_cast<uint64_t>(config.vec_env.seed));
  if (links.size() > 1) vehicle.AddLink(mavlink::LinkMode::kSitlGcs);
  vehicle.set_mocap(o.mocap);

  // The line a client waits for (stderr, so that --json's stdout stays one object).
  // Home (the local frame's origin) in the arena's ENU: `airpilot fly --origin` takes it.
  fmt::print(stderr, "sitl: a PX4 quadrotor (sysid 1) on {}{}, home {},{},{} (ENU m){}\n", where[0],
             o.lockstep ? ", lockstep" : fmt::format(", {} x real time", o.speed), home.x(),
             home.y(), home.z(),
             links.size() > 1 ? fmt::format("; GCS link {}", where[1]) : std::string());
  std::fflush(stderr);

  StopToken stop;
  const StopOnSignals signals(stop);
  const int n = static_cast<int>(links.size());
  std::vector<std::vector<mavlink::Frame>> out(n);
  std::vector<std::vector<mavlink::Frame>*> outs;
  for (auto& o_i : out) outs.push_back(&o_i);
  std::vector<uint64_t> received(n, 0);
  auto flush = [&] {
    for (int i = 0; i < n; ++i) {
      for (const mavlink::Frame& f : out[i]) links[i]->Send(f.span());
      out[i].clear();
    }
  };
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  std::vector<double> setpoint_at;  // wall [s] of each setpoint received on --link
  // The next packet from any link within `wait`; *from: its link. With a second link, --link
  // is waited on in slices of 1 ms and the GCS link looked at between them.
  mavlink::Packet p;
  int from = 0;
  auto receive = [&](double wait_s) {
    const double until = elapsed() + std::max(0.0, wait_s);
    for (;;) {
      const double left = until - elapsed();
      double slice = std::max(0.0, left);
      if (n > 1) slice = std::min(slice, 1e-3);
      // Whole milliseconds in poll, the rest of a millisecond asleep (a packet waits for it).
      const auto ms = std::chrono::milliseconds(static_cast<int64_t>(std::floor(slice * 1000)));
      if (ms.count() == 0 && slice > 0) {
        std::this_thread::sleep_for(std::chrono::duration<double>(slice));
      }
      if (links[0]->Receive(&p, ms)) {
        from = 0;
      } else if (n > 1 && links[1]->Receive(&p, std::chrono::milliseconds(0))) {
        from = 1;
      } else if (until - elapsed() > 0) {
        continue;
      } else {
        return false;
      }
      ++received[from];
      if (from == 0 && p.msgid == mavlink::SetPositionTargetLocalNed::kId) {
        setpoint_at.push_back(elapsed());
      }
      vehicle.Handle(p, &out[from], from);
      return true;
    }
  };
  uint64_t physics_steps = 0;
  const int per_period = vehicle.steps_per_period();
  vehicle.Step(outs);  // the first agent period: the first heartbeat and streams
  physics_steps += per_period;
  flush();
  while (!stop.requested() && (o.duration <= 0 || vehicle.time() < o.duration - 1e-9)) {
    if (o.lockstep) {
      if (!receive(0.1)) continue;
      // Time stands still between setpoints, so the 1 Hz HEARTBEAT would never reach a client
      // that waits for one before it streams (MAVSDK, `airpilot fly`): each HEARTBEAT received
      // is answered with one.
      if (p.msgid == mavlink::Heartbeat::kId) {
        vehicle.SendNow(mavlink::Heartbeat::kId, &out[from], from);
      }
      flush();
      if (from == 0 && p.msgid == mavlink::SetPositionTargetLocalNed::kId) {
        vehicle.Step(outs);
        physics_steps += per_period;
        flush();
      }
      continue;
    }
    // Real time: packets until the next physics step's end is due, then that step and its
    // messages.
    const double due = (vehicle.time() + vehicle.physics_dt()) / o.speed;
    while (!stop.requested() && receive(due - elapsed())) flush();
    if (stop.requested()) break;
    vehicle.SubStep(outs);
    ++physics_steps;
    flush();
  }
  const double wall = elapsed();
  timespec cpu{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
  const double cpu_s = static_cast<double>(cpu.tv_sec) + cpu.tv_nsec * 1e-9;
  // The setpoints' arrival: intervals, and (real time) their deviation from the agent period.
  std::vector<double> interval_ms, jitter_ms;
  const double period_ms = 1e3 / config.task.agent_rate_hz / o.speed;
  for (size_t i = 1; i < setpoint_at.size(); ++i) {
    interval_ms.push_back((setpoint_at[i] - setpoint_at[i - 1]) * 1e3);
    jitter_ms.push_back(std::abs(interval_ms.back() - period_ms));
  }
  const mavlink::LinkStats& s = links[0]->stats();
  const long steps = static_cast<long>(physics_steps / per_period);
  if (o.common.json) {
    auto link_object = [&](JsonWriter& j, int i) {
      const mavlink::LinkStats& st = links[i]->stats();
      j.Value("packets_received", static_cast<long>(received[i]))
          .Value("packets_dropped", static_cast<long>(st.parser.dropped()))
          .Value("frames_sent", static_cast<long>(st.frames_sent))
          .Value("send_failures", static_cast<long>(st.send_failures));
    };
    JsonWriter j;
    j.BeginObject()
        .Value("link", where[0])
        .Value("sim_time_s", vehicle.time())
        .Value("wall_time_s", wall)
        .Value("cpu_time_s", cpu_s)
        .Value("steps", steps)
        .Value("physics_steps", static_cast<long>(physics_steps));
    link_object(j, 0);
    j.Value("setpoints_received", static_cast<long>(setpoint_at.size()))
        .Value("setpoint_interval_ms_median", stats::NearestRankQuantile(interval_ms, 0.5))
        .Value("setpoint_interval_ms_p99", stats::NearestRankQuantile(interval_ms, 0.99))
        .Value("setpoint_interval_ms_max", stats::NearestRankQuantile(interval_ms, 1.0));
    if (!o.lockstep) {
      j.Value("setpoint_period_ms", period_ms)
          .Value("setpoint_jitter_ms_median", stats::NearestRankQuantile(jitter_ms, 0.5))
          .Value("setpoint_jitter_ms_p99", stats::NearestRankQuantile(jitter_ms, 0.99))
          .Value("setpoint_jitter_ms_max", stats::NearestRankQuantile(jitter_ms, 1.0));
    }
    if (n > 1) {
      j.BeginObject("gcs").Value("link", where[1]);
      link_object(j, 1);
      j.EndObject();
    }
    j.Value("armed", vehicle.endpoint().armed())
        .Value("mode", mavlink::Px4ModeName(vehicle.endpoint().mode()))
        .EndObject();
    fmt::print("{}\n", j.str());
  } else {
    uint64_t in = 0;
    for (uint64_t r : received) in += r;
    fmt::print(
        "sitl: {:.2f} s simulated in {:.2f} s; {} packets in ({} dropped), {} frames out; {} "
        "{}\n",
        vehicle.time(), wall, in, s.parser.dropped(), s.frames_sent,
        vehicle.endpoint().armed() ? "armed" : "disarmed",
        mavlink::Px4ModeName(vehicle.endpoint().mode()));
  }
  return kExitOk;
}

}  // namespace

void RegisterSitlCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<SitlOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sitl", "run the drone as a PX4 v1.14 vehicle over MAVLink (docs/mavlink.md)");
  AddCommonOptions(cmd, options->common);
  cmd->add_option("--link", options->link,
                  "udpin://[HOST]:PORT (default udpin://:14540), udp://HOST:PORT or "
                  "serial:///dev/PATH:BAUD");
  cmd->add_option("--gcs", options->gcs,
                  "a second link as PX4 SITL's for QGroundControl, e.g. udp://127.0.0.1:14550 "
                  "(its GCS stream rates)");
  cmd->add_option("--speed", options->speed, "F x real time (default 1)")->type_name("F");
  cmd->add_flag("--lockstep", options->lockstep,
                "advance one agent period per setpoint received (the gym's extension)");
  cmd->add_flag("--mocap", options->mocap,
                "send the true state as ODOMETRY (MAV_ESTIMATOR_TYPE_MOCAP) after every physics "
                "step, as a motion-capture system would (the gym's extension)");
  cmd->add_option("--duration", options->duration, "simulated seconds (default: until SIGINT)")
      ->type_name("S");
  cmd->callback(
      [options, exit_code] { *exit_code = RunGuarded("sitl", [&] { return RunSitl(*options); }); });
}

}  // namespace airpilot
