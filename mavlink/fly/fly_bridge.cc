#include "mavlink/fly/fly_bridge.h"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include "envs/airpilot_task.h"
#include "envs/frames.h"
#include "mavlink/px4_endpoint.h"

namespace airpilot::mavlink {
namespace {

constexpr uint8_t kOwnSysid = 1;     // PX4's MAV_SYS_ID default: a companion shares it
constexpr uint8_t kOwnCompid = 191;  // MAV_COMP_ID_ONBOARD_COMPUTER
constexpr uint8_t kResultInProgress = 5;
constexpr uint16_t kCmdResetEpisode = 31010;  // the gym's (SitlVehicle::kCmdResetEpisode)

std::string Point(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return buf;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

std::string ModeName(uint32_t custom_mode) {
  Px4Mode m;
  m.main = static_cast<uint8_t>((custom_mode >> 16) & 0xFF);
  m.sub = static_cast<uint8_t>((custom_mode >> 24) & 0xFF);
  return Px4ModeName(m);
}

}  // namespace

std::string MavResultName(uint8_t result) {
  switch (result) {
    case 0:
      return "ACCEPTED";
    case 1:
      return "TEMPORARILY_REJECTED";
    case 2:
      return "DENIED";
    case 3:
      return "UNSUPPORTED";
    case 4:
      return "FAILED";
    case 5:
      return "IN_PROGRESS";
    case 6:
      return "CANCELLED";
    default:
      return "result " + std::to_string(result);
  }
}

FlyBridge::FlyBridge(const FlyParams& params, Link& link, agents::Controller& controller,
                     const StopToken& stop, std::function<void(const std::string&)> log)
    : params_(params),
      link_(link),
      controller_(controller),
      stop_(stop),
      log_(std::move(log)),
      encoder_(kOwnSysid, kOwnCompid),
      control_(params.task, params.target),
      t0_(std::chrono::steady_clock::now()) {
  stream_period_ = 1.0 / params_.stream_hz;
}

double FlyBridge::Now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void FlyBridge::SendHeartbeat() {
  Heartbeat hb;
  hb.type = mav::kTypeOnboardController;
  hb.autopilot = mav::kAutopilotInvalid;
  hb.system_status = mav::kStateActive;
  link_.Send(encoder_(hb).span());
  heartbeat_sent_at_ = Now();
}

void FlyBridge::SendSetpoint() {
  setpoint_.time_boot_ms = static_cast<uint32_t>(Now() * 1e3);
  link_.Send(encoder_(setpoint_).span());
  setpoint_at_ = Now();
  ++report_.setpoints_sent;
}

void FlyBridge::Handle(const Packet& p) {
  if (!have_vehicle_) {
    const auto hb = Decode<Heartbeat>(p);
    if (!hb || hb->autopilot != mav::kAutopilotPx4) return;
    have_vehicle_ = true;
    sysid_ = p.sysid;
    compid_ = p.compid;
    log_("a PX4 autopilot: system " + std::to_string(sysid_) + ", component " +
         std::to_string(compid_) + ", " + ModeName(hb->custom_mode));
  }
  if (p.sysid != sysid_ || p.compid != compid_) return;  // another system or component
  if (const auto hb = Decode<Heartbeat>(p)) {
    heartbeat_at_ = Now();
    ++heartbeat_count_;
    ++report_.heartbeats;
    const bool armed = (hb->base_mode & mav::kModeFlagSafetyArmed) != 0;
    if (watch_mode_ && hb->custom_mode != mav::Px4CustomMode(mav::kPx4MainOffboard)) {
      throw Stop{"the vehicle left OFFBOARD (now " + ModeName(hb->custom_mode) +
                     "): a pilot or a failsafe took over; the controller stopped",
                 false};
    }
    if (watch_mode_ && !armed) throw Stop{"the vehicle disarmed; the controller stopped", false};
    mode_ = hb->custom_mode;
    armed_ = armed;
    report_.mode = ModeName(mode_);
  } else if (const auto l = Decode<LocalPositionNed>(p)) {
    position_ = *l;
    position_at_ = Now();
    ++position_count_;
    ++report_.telemetry;
  } else if (const auto a = Decode<Attitude>(p)) {
    attitude_ = *a;
    attitude_at_ = Now();
    ++attitude_count_;
    ++report_.telemetry;
  } else if (const auto o = Decode<Odometry>(p)) {
    if (o->estimator_type == mav::kEstimatorTypeMocap && o->frame_id == mav::kFrameLocalNed &&
        o->child_frame_id == mav::kFrameBodyFrd) {
      ++report_.mocap;
      if (mocap_.size() >= 1024) mocap_.pop_front();  // no step came to take them (before a leg)
      mocap_.push_back(*o);
    }
  } else if (const auto ack = Decode<CommandAck>(p)) {
    if (pending_command_ && ack->command == *pending_command_ && ack->result != kResultInProgress) {
      ack_result_ = ack->result;
    }
  } else if (const auto ts = Decode<Timesync>(p)) {
    if (ts->tc1 == 0) {  // a request: answered with our clock, as a companion should
      Timesync reply;
      reply.tc1 = static_cast<int64_t>(Now() * 1e9) + 1;
      reply.ts1 = ts->ts1;
      reply.target_system = sysid_;
      reply.target_component = compid_;
      link_.Send(encoder_(reply).span());
    }
  } else if (const auto text = Decode<StatusText>(p)) {
    log_("vehicle: " + std::string(text->text.data(), strnlen(text->text.data(), 50)));
  }
}

void FlyBridge::Poll(double wait_s) {
  const double now = Now();
  double wake = now + std::max(0.0, wait_s);
  if (streaming_) wake = std::min(wake, setpoint_at_ + stream_period_);
  wake = std::min(wake, heartbeat_sent_at_ + 1.0);
  const double left = std::max(0.0, wake - now);
  Packet p;
  if (link_.Receive(&p, std::chrono::milliseconds(static_cast<int64_t>(std::ceil(left * 1e3))))) {
    Handle(p);
  }
  const double t = Now();
  if (t >= heartbeat_sent_at_ + 1.0) SendHeartbeat();  // 1 Hz, so that a udpin vehicle hears us
  if (streaming_ && t >= setpoint_at_ + stream_period_) SendSetpoint();
  if (watch_stop_ && stop_.requested()) {
    throw Stop{
        std::string("interrupted (") + (stop_.signal() == SIGTERM ? "SIGTERM" : "SIGINT") + ")",
        false};
  }
  if (watch_link_ && t - heartbeat_at_ > params_.link_timeout_s) {
    throw Stop{
        "no HEARTBEAT from the vehicle for " + Num(params_.link_timeout_s) + " s: the link is lost",
        true};
  }
  if (watch_telemetry_) {
    const double age = t - std::min(position_at_, attitude_at_);
    if (age > params_.telemetry_timeout_s) {
      throw Stop{std::string("telemetry stalled: no ") +
                     (position_at_ <= attitude_at_ ? "LOCAL_POSITION_NED" : "ATTITUDE") +
                     " for more than " + Num(params_.telemetry_timeout_s) + " s",
                 true};
    }
  }
}

void FlyBridge::WaitUntil(const std::function<bool()>& done, double timeout_s,
                          const std::string& what, bool hold) {
  const double deadline = Now() + timeout_s;
  while (!done()) {
    if (Now() >= deadline) throw Stop{what, hold};
    Poll(deadline - Now());
  }
}

uint8_t FlyBridge::Command(uint16_t command, const std::array<float, 7>& params,
                           const std::string& what) {
  for (int attempt = 0; attempt < params_.command_tries; ++attempt) {
    CommandLong c;
    c.target_system = sysid_;
    c.target_component = compid_;
    c.command = command;
    c.confirmation = static_cast<uint8_t>(std::min(attempt, 255));
    c.param1 = params[0];
    c.param2 = params[1];
    c.param3 = params[2];
    c.param4 = params[3];
    c.param5 = params[4];
    c.param6 = params[5];
    c.param7 = params[6];
    pending_command_ = command;
    ack_result_.reset();
    link_.Send(encoder_(c).span());
    ++report_.commands_sent;
    const double deadline = Now() + params_.command_timeout_s;
    while (!ack_result_ && Now() < deadline) Poll(deadline - Now());
    if (!ack_result_) continue;  // no answer: sent again (MAVSDK does the same)
    const uint8_t result = *ack_result_;
    pending_command_.reset();
    if (result == mav::kResultTemporarilyRejected && attempt + 1 < params_.command_tries) {
      const double until = Now() + params_.command_timeout_s;
      while (Now() < until) Poll(until - Now());
      continue;
    }
    return result;
  }
  pending_command_.reset();
  throw Stop{what + ": no COMMAND_ACK after " + std::to_string(params_.command_tries) + " tries",
             true};
}

void FlyBridge::RequireAccepted(uint16_t command, const std::array<float, 7>& params,
                                const std::string& what) {
  const uint8_t result = Command(command, params, what);
  if (result != mav::kResultAccepted) {
    throw Stop{what + " refused: COMMAND_ACK " + MavResultName(result), true};
  }
  log_(what + ": ACCEPTED");
}

void FlyBridge::Hold(bool zero_velocity) {
  hold_tried_ = true;
  // Only the command's own bounded tries from here: the hold is asked for even on a link that
  // lost its heartbeat.
  watch_mode_ = watch_telemetry_ = watch_link_ = watch_stop_ = false;
  TaskSetpoint zero;
  zero.yaw = params_.task.yaw;
  setpoint_ = SetpointMessage(zero, params_.origin, 0, sysid_, compid_);
  if (zero_velocity) {
    streaming_ = true;
    stream_period_ = 1.0 / params_.stream_hz;
    SendSetpoint();
    const double until = Now() + params_.zero_velocity_s;
    while (Now() < until) Poll(until - Now());
  }
  const Px4Mode hold = params_.land ? kModeLand : kModeHold;
  RequireAccepted(mav::kCmdDoSetMode,
                  {static_cast<float>(mav::kModeFlagCustomModeEnabled |
                                      (armed_ ? mav::kModeFlagSafetyArmed : 0)),
                   static_cast<float>(hold.main), static_cast<float>(hold.sub), 0, 0, 0, 0},
                  "DO_SET_MODE " + Px4ModeName(hold));
  streaming_ = false;
}

std::optional<FlyBridge::Judged> FlyBridge::JudgeStep() {
  const int64_t at_us = static_cast<int64_t>(position_->time_boot_ms) * 1000;
  auto truth = mocap_.end();
  for (auto it = mocap_.begin(); it != mocap_.end(); ++it) {
    if (std::llabs(static_cast<int64_t>(it->time_usec) - at_us) <= kMocapMatchUs) truth = it;
  }
  if (truth == mocap_.end()) {
    ++report_.telemetry_samples;
    return std::nullopt;
  }
  Judged j{MeasurementOf(*truth, params_.origin), 0.0};
  // As the env's: the largest tilt of the period's physics steps, each taken at its start (the
  // previous step's truth included, this one's not); a single sample: its own.
  bool any = false;
  for (auto it = mocap_.begin(); it != truth; ++it) {
    if (it->time_usec >= truth->time_usec) continue;
    j.max_tilt_deg = std::max(j.max_tilt_deg, TiltDeg(MeasurementOf(*it, params_.origin)));
    any = true;
  }
  if (!any) j.max_tilt_deg = TiltDeg(j.state);
  mocap_.erase(mocap_.begin(), truth);  // the truth starts the next period
  ++report_.mocap_samples;
  return j;
}

void FlyBridge::RecordSample(const disturbances::Measurement& meas) {
  TrajectorySample x;
  x.time_s = (position_->time_boot_ms - leg_start_ms_) * 1e-3;
  x.position = meas.position;
  x.velocity = meas.velocity;
  x.attitude = meas.attitude;
  x.target = control_.target();
  const PidGains& g = control_.gains();
  x.gains = Eigen::Vector3d(g.kp, g.ki, g.kd);
  x.motors.setConstant(std::nan(""));
  x.wind.setConstant(std::nan(""));
  report_.trajectory.samples.push_back(x);
  report_.setpoints.push_back(Eigen::Vector4d::Constant(std::nan("")));
}

void FlyBridge::FlyLeg() {
  const double period_ms = 1e3 / params_.task.agent_rate_hz;
  const double slack_ms = std::min(5.0, period_ms / 4);
  const std::vector<Eigen::Vector3d>& waypoints = params_.waypoints;
  const bool mission = !waypoints.empty();
  size_t current = 1;  // the waypoint flown to (a mission's); 0 is the start
  disturbances::Measurement meas = MeasurementOf(*position_, *attitude_, params_.origin);
  if (!control_.InsideArena(meas.position)) {
    throw Stop{"the vehicle is outside the arena (task.arena_min/max) at " + Point(meas.position) +
                   " as the flight begins: nothing was flown (is --origin right?)",
               true};
  }
  std::optional<Judged> judged = JudgeStep();
  control_.Begin(meas, judged ? judged->state.position : meas.position);
  leg_begun_ = true;
  leg_start_ms_ = position_->time_boot_ms;
  RecordSample(judged ? judged->state : meas);
  log_((mission ? "mission of " + std::to_string(waypoints.size() - 1) + " waypoints from "
                : "leg from ") +
       Point(meas.position) + " to " +
       Point(mission ? Eigen::Vector3d(waypoints.back()) : params_.target));
  stream_period_ = params_.keep_alive_s;
  float action[TaskParams::kActionSize];
  for (int steps = 1;; ++steps) {
    uint32_t flags = 0;
    const TaskSetpoint sp = control_.Act(controller_, action, flags);
    if ((flags & kActionInvalid) != 0 || !sp.value.allFinite()) {
      throw Stop{"the controller gave a non-finite action (" + Num(action[0]) + ", " +
                     Num(action[1]) + ", " + Num(action[2]) + ")",
                 true};
    }
    setpoint_ = SetpointMessage(sp, params_.origin, 0, sysid_, compid_);
    SendSetpoint();
    report_.latency_s.push_back(Now() - position_at_);
    report_.position_setpoints = sp.position;
    report_.setpoints.back() << sp.value, sp.yaw;
    // The next agent period, on the vehicle's clock: both messages at least one period on.
    const double next_ms = position_->time_boot_ms + period_ms - slack_ms;
    WaitUntil(
        [&] { return position_->time_boot_ms >= next_ms && attitude_->time_boot_ms >= next_ms; },
        1e9, "", true);
    meas = MeasurementOf(*position_, *attitude_, params_.origin);
    judged = JudgeStep();
    const bool settled = judged
                             ? control_.Update(meas, judged->state.position, judged->max_tilt_deg)
                             : control_.Update(meas);
    RecordSample(judged ? judged->state : meas);
    if (!control_.InsideArena(meas.position)) {
      throw Stop{"the vehicle left the arena (task.arena_min/max) at " + Point(meas.position),
                 true};
    }
    if (TiltDeg(meas) > params_.task.crash_tilt) {
      throw Stop{"the vehicle tilted past task.crash_tilt (" + Num(TiltDeg(meas)) + " deg)", true};
    }
    const double time_s = report_.trajectory.samples.back().time_s;
    if (settled && (!mission || current == waypoints.size() - 1)) {
      report_.reached_goal = mission;
      // As FlyMission: the leg's start plus its settling time.
      const LegMetrics leg = control_.Metrics();
      report_.time_s = time_s - leg.duration_s + leg.settling_time_s;
      return;
    }
    // The episode's length (a mission's: its time limit), over all its legs.
    if (steps >= params_.task.episode_steps) {
      report_.time_s = time_s;
      return;
    }
    if (!mission) continue;
    const size_t next = planning::NextWaypoint(params_.setpoint_mode, params_.acceptance_radius,
                                               waypoints, current, meas.position, time_s);
    if (next != current) {
      report_.legs.push_back(control_.Metrics());
      report_.waypoints_sent += static_cast<int>(next - current);
      current = next;
      control_.SetTarget(waypoints[current]);
    }
  }
}

FlyReport FlyBridge::Run() {
  try {
    log_("waiting for a PX4 HEARTBEAT on " + link_.url().text);
    WaitUntil([&] { return have_vehicle_; }, params_.link_timeout_s,
              "no HEARTBEAT from a PX4 autopilot on " + link_.url().text + " within " +
                  Num(params_.link_timeout_s) + " s",
              false);
    report_.sysid = sysid_;
    watch_link_ = true;
    // At least 50 Hz: two samples per agent period at the gym's 25 Hz.
    const float interval_us = static_cast<float>(1e6 / std::max(params_.stream_hz, 50.0));
    RequireAccepted(mav::kCmdSetMessageInterval,
                    {static_cast<float>(LocalPositionNed::kId), interval_us, 0, 0, 0, 0, 0},
                    "SET_MESSAGE_INTERVAL LOCAL_POSITION_NED");
    RequireAccepted(mav::kCmdSetMessageInterval,
                    {static_cast<float>(Attitude::kId), interval_us, 0, 0, 0, 0, 0},
                    "SET_MESSAGE_INTERVAL ATTITUDE");
    // Zero velocity streamed from here on: PX4 wants more than a second of it before OFFBOARD
    // (and a lockstep vehicle steps, and so reports, only on setpoints).
    TaskSetpoint zero;
    zero.yaw = params_.task.yaw;
    setpoint_ = SetpointMessage(zero, params_.origin, 0, sysid_, compid_);
    streaming_ = true;
    SendSetpoint();
    const double offboard_at = Now() + params_.stream_before_offboard_s;
    WaitUntil([&] { return position_ && attitude_; }, params_.link_timeout_s,
              "no LOCAL_POSITION_NED and ATTITUDE from the vehicle within " +
                  Num(params_.link_timeout_s) + " s (no position estimate?)",
              false);
    watch_telemetry_ = true;
    const Eigen::Vector3d at = MeasurementOf(*position_, *attitude_, params_.origin).position;
    // With --sitl-reset the drone is put at task.start first (checked as the leg begins).
    if (!params_.sitl_reset && !control_.InsideArena(at)) {
      throw Stop{"the vehicle is outside the arena (task.arena_min/max) at " + Point(at) +
                     ": nothing was flown (is --origin right?)",
                 false};
    }
    while (Now() < offboard_at) Poll(offboard_at - Now());
    offboard_asked_ = true;
    RequireAccepted(mav::kCmdDoSetMode,
                    {static_cast<float>(mav::kModeFlagCustomModeEnabled |
                                        (armed_ ? mav::kModeFlagSafetyArmed : 0)),
                     static_cast<float>(mav::kPx4MainOffboard), 0, 0, 0, 0, 0},
                    "DO_SET_MODE OFFBOARD");
    if (params_.arm) {
      RequireAccepted(mav::kCmdComponentArmDisarm, {1, 0, 0, 0, 0, 0, 0},
                      "COMPONENT_ARM_DISARM (arm)");
    } else {
      log_("waiting for a pilot to arm the vehicle");
    }
    // A HEARTBEAT that shows it: OFFBOARD runs, armed.
    const uint64_t seen = heartbeat_count_;
    WaitUntil(
        [&] {
          return heartbeat_count_ > seen && armed_ &&
                 mode_ == mav::Px4CustomMode(mav::kPx4MainOffboard);
        },
        params_.arm ? params_.link_timeout_s : params_.arm_timeout_s,
        params_.arm ? "no HEARTBEAT showing OFFBOARD and armed after both were accepted"
                    : "not armed in OFFBOARD within " + Num(params_.arm_timeout_s) +
                          " s (arm it, or pass --arm)",
        true);
    watch_mode_ = true;
    if (params_.sitl_reset) {
      // The stream pauses for the ACK (lockstep: no step in between), then the reset's own
      // telemetry starts the leg.
      streaming_ = false;
      const Eigen::Vector3d ned =
          frames::EnuToNed(Eigen::Vector3d(params_.task.start.data()) - params_.origin);
      RequireAccepted(kCmdResetEpisode,
                      {static_cast<float>(ned.x()), static_cast<float>(ned.y()),
                       static_cast<float>(ned.z()), 0, 0, 0, 0},
                      "the episode reset (COMMAND_LONG 31010, airpilot sitl only)");
      // What came before the ACK is of the state before the reset; its own follows the ACK.
      const uint64_t p0 = position_count_, a0 = attitude_count_;
      WaitUntil([&] { return position_count_ > p0 && attitude_count_ > a0; },
                params_.telemetry_timeout_s, "no telemetry after the episode reset", true);
      streaming_ = true;
    }
    FlyLeg();
    report_.legs.push_back(control_.Metrics());
    leg_begun_ = false;
    if (params_.waypoints.empty()) {
      log_(report_.legs.back().settled ? "leg settled" : "leg ended unsettled (its time limit)");
    } else {
      log_(report_.reached_goal ? "mission: settled at the goal after " +
                                      std::to_string(report_.waypoints_sent) + " waypoints"
                                : "mission: the goal not reached within mission.time_limit");
    }
    Hold(false);
    report_.completed = true;
  } catch (const Stop& s) {
    report_.stopped = s.reason;
    if (leg_begun_) report_.legs.push_back(control_.Metrics());
    log_("stopped: " + s.reason);
    const bool interrupted = s.reason.rfind("interrupted", 0) == 0;
    if (offboard_asked_ && (s.hold || interrupted) && !hold_tried_) {
      try {
        Hold(s.hold && !interrupted);
      } catch (const Stop& again) {
        report_.stopped += "; then " + again.reason;
        log_("then: " + again.reason);
      }
    }
  }
  report_.wall_s = Now();
  return report_;
}

}  // namespace airpilot::mavlink
