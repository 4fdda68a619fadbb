#include "mavlink/px4_endpoint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace airpilot::mavlink {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr uint16_t kForceMagic = 21196;  // COMPONENT_ARM_DISARM p2: force
// POSITION_TARGET_TYPEMASK bits (a set bit ignores the field).
constexpr uint16_t kIgnoreX = 1, kIgnoreY = 2, kIgnoreZ = 4, kIgnoreVx = 8, kIgnoreVy = 16,
                   kIgnoreVz = 32, kIgnoreAx = 64, kIgnoreAy = 128, kIgnoreAz = 256,
                   kForceSet = 512, kIgnoreYaw = 1024, kIgnoreYawRate = 2048;

// PX4's default rates [Hz] of an onboard (API) link and a normal (GCS) link (MAIN), and of
// SITL's GCS link (normal with SITL's `mavlink stream -r 50` overrides, RCM); 0 = off.
struct DefaultRate {
  uint32_t msgid;
  double onboard_hz;
  double normal_hz;
  double sitl_gcs_hz;
};
constexpr DefaultRate kDefaultRates[] = {
    {Heartbeat::kId, 1, 1, 1},
    {SysStatus::kId, 5, 1, 1},
    {SystemTime::kId, 1, 0, 0},
    {Attitude::kId, 100, 15, 50},
    {AttitudeQuaternion::kId, 50, 10, 50},
    {LocalPositionNed::kId, 30, 1, 50},
    {PositionTargetLocalNed::kId, 10, 1.5, 50},
    {Timesync::kId, 10, 0, 0},
    {ExtendedSysState::kId, 5, 1, 1},
};
// A stream is due this long before its time (Tick).
constexpr double kDueTolerance = 1e-6;

// Rotates v (FRD) into NED by q (w, x, y, z).
std::array<float, 3> Rotate(const std::array<float, 4>& q, const std::array<float, 3>& v) {
  const float w = q[0], x = q[1], y = q[2], z = q[3];
  return {
      (1 - 2 * (y * y + z * z)) * v[0] + 2 * (x * y - w * z) * v[1] + 2 * (x * z + w * y) * v[2],
      2 * (x * y + w * z) * v[0] + (1 - 2 * (x * x + z * z)) * v[1] + 2 * (y * z - w * x) * v[2],
      2 * (x * z - w * y) * v[0] + 2 * (y * z + w * x) * v[1] + (1 - 2 * (x * x + y * y)) * v[2]};
}

float Yaw(const std::array<float, 4>& q) {
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

}  // namespace

std::string Px4ModeName(const Px4Mode& m) {
  switch (m.main) {
    case mav::kPx4MainManual:
      return "MANUAL";
    case mav::kPx4MainAltctl:
      return "ALTCTL";
    case mav::kPx4MainPosctl:
      return "POSCTL";
    case mav::kPx4MainOffboard:
      return "OFFBOARD";
    case mav::kPx4MainAuto:
      switch (m.sub) {
        case mav::kPx4AutoTakeoff:
          return "AUTO.TAKEOFF";
        case mav::kPx4AutoLoiter:
          return "AUTO.LOITER";
        case mav::kPx4AutoRtl:
          return "AUTO.RTL";
        case mav::kPx4AutoLand:
          return "AUTO.LAND";
      }
      return "AUTO." + std::to_string(m.sub);
  }
  return "mode " + std::to_string(m.main) + "." + std::to_string(m.sub);
}

Px4Endpoint::Px4Endpoint(const Params& params) : params_(params) {
  AddLink(params.onboard_link ? LinkMode::kOnboard : LinkMode::kNormal);
}

int Px4Endpoint::AddLink(LinkMode mode) {
  LinkState link{Encoder(params_.sysid, params_.compid), {}};
  for (const DefaultRate& r : kDefaultRates) {
    const double hz = mode == LinkMode::kOnboard  ? r.onboard_hz
                      : mode == LinkMode::kNormal ? r.normal_hz
                                                  : r.sitl_gcs_hz;
    const double interval = hz > 0 ? 1.0 / hz : 0.0;
    link.streams.push_back({r.msgid, interval, interval, 0.0});
  }
  links_.push_back(std::move(link));
  return static_cast<int>(links_.size()) - 1;
}

Px4Endpoint::Stream* Px4Endpoint::FindStream(uint32_t msgid, int link) {
  for (Stream& s : links_.at(link).streams) {
    if (s.msgid == msgid) return &s;
  }
  return nullptr;
}

double Px4Endpoint::StreamInterval(uint32_t msgid, int link) const {
  for (const Stream& s : links_.at(link).streams) {
    if (s.msgid == msgid) return s.interval;
  }
  return 0;
}

bool Px4Endpoint::StreamFresh(double t) const {
  return last_setpoint_ && t < last_setpoint_->received_s + params_.com_of_loss_t;
}

bool Px4Endpoint::CanRun(const Px4Mode& m, double t) const {
  if (m == kModeOffboard) return StreamFresh(t);
  if (m.main == mav::kPx4MainAuto) return true;  // a local position estimate is assumed
  return params_.manual_control;                 // POSCTL, ALTCTL, MANUAL, STABILIZED, ACRO
}

std::optional<OffboardSetpoint> Px4Endpoint::setpoint() const {
  if (!(nav_ == kModeOffboard) || !last_setpoint_) return std::nullopt;
  return last_setpoint_;
}

void Px4Endpoint::StatusText(uint8_t severity, const std::string& text, std::vector<Frame>* out,
                             int link) {
  mavlink::StatusText s;
  s.severity = severity;
  std::copy_n(text.begin(), std::min(text.size(), s.text.size()), s.text.begin());
  out->push_back(links_[link].encoder(s));
}

uint8_t Px4Endpoint::SetMode(uint8_t base_mode, uint8_t main, uint8_t sub, double t) {
  // Without CUSTOM_MODE_ENABLED PX4 decodes the base_mode bits instead; not supported here.
  if (!(base_mode & mav::kModeFlagCustomModeEnabled)) return mav::kResultUnsupported;
  Px4Mode m{main, main == mav::kPx4MainAuto ? sub : uint8_t{0}};
  if (main == mav::kPx4MainAuto && sub == 0) m.sub = mav::kPx4AutoLoiter;
  if (main < mav::kPx4MainManual || main > 7) return mav::kResultUnsupported;
  // Disarmed, any mode may be chosen; armed, only one that can run now (UMI).
  if (armed_ && !CanRun(m, t)) return mav::kResultTemporarilyRejected;
  intended_ = m;
  failsafe_ = false;
  nav_ = m;
  return mav::kResultAccepted;
}

uint8_t Px4Endpoint::HandleCommand(const CommandLong& c, double t, std::vector<Frame>* out,
                                   int link) {
  switch (c.command) {
    case mav::kCmdComponentArmDisarm:
      if (c.param1 == 1.0f) {
        if (armed_) return mav::kResultAccepted;
        if (!CanRun(intended_, t))
          return mav::kResultTemporarilyRejected;  // e.g. OFFBOARD, no stream
        armed_ = true;
        armed_at_ = t;
        took_off_ = false;
        nav_ = intended_;
        return mav::kResultAccepted;
      }
      if (c.param1 == 0.0f) {
        if (!armed_) return mav::kResultAccepted;
        if (!state_.landed && c.param2 != kForceMagic) return mav::kResultTemporarilyRejected;
        armed_ = false;
        failsafe_ = false;
        return mav::kResultAccepted;
      }
      StatusText(2, "Unsupported ARM_DISARM param", out, link);
      return mav::kResultUnsupported;
    case mav::kCmdDoSetMode:
      return SetMode(static_cast<uint8_t>(c.param1), static_cast<uint8_t>(c.param2),
                     static_cast<uint8_t>(c.param3), t);
    case mav::kCmdNavTakeoff:
      return SetMode(mav::kModeFlagCustomModeEnabled, mav::kPx4MainAuto, mav::kPx4AutoTakeoff, t);
    case mav::kCmdNavLand:
      return SetMode(mav::kModeFlagCustomModeEnabled, mav::kPx4MainAuto, mav::kPx4AutoLand, t);
    case mav::kCmdSetMessageInterval: {
      const uint32_t id = static_cast<uint32_t>(c.param1);
      Stream* s = FindStream(id, link);  // this link's stream only, as in PX4
      if (s == nullptr || id == Heartbeat::kId) return mav::kResultFailed;
      if (c.param2 < 0) {
        s->interval = 0;
      } else if (c.param2 == 0) {
        s->interval = s->default_interval;
      } else {
        s->interval = c.param2 * 1e-6;
      }
      s->next_due = t;
      return mav::kResultAccepted;
    }
    case mav::kCmdRequestMessage: {
      const uint32_t id = static_cast<uint32_t>(c.param1);
      if (FindStream(id, link) == nullptr) return mav::kResultDenied;
      Emit(id, t, out, link);
      return mav::kResultAccepted;
    }
  }
  return mav::kResultUnsupported;  // no module handles it (believed, not traced: reference §5)
}

void Px4Endpoint::HandleSetpoint(const SetPositionTargetLocalNed& s, double t,
                                 std::vector<Frame>* out, int link) {
  if ((s.target_system != 0 && s.target_system != params_.sysid) ||
      (s.target_component != 0 && s.target_component != params_.compid)) {
    return;
  }
  if (s.coordinate_frame != mav::kFrameLocalNed && s.coordinate_frame != mav::kFrameBodyNed) {
    StatusText(4,
               "SET_POSITION_TARGET_LOCAL_NED coordinate frame " +
                   std::to_string(s.coordinate_frame) + " unsupported",
               out, link);
    return;
  }
  const uint16_t m = s.type_mask;
  auto pick = [&](float v, uint16_t bit) { return (m & bit) ? kNaN : v; };
  OffboardSetpoint sp;
  sp.position = {pick(s.x, kIgnoreX), pick(s.y, kIgnoreY), pick(s.z, kIgnoreZ)};
  sp.velocity = {pick(s.vx, kIgnoreVx), pick(s.vy, kIgnoreVy), pick(s.vz, kIgnoreVz)};
  sp.acceleration = {pick(s.afx, kIgnoreAx), pick(s.afy, kIgnoreAy), pick(s.afz, kIgnoreAz)};
  sp.yaw = pick(s.yaw, kIgnoreYaw);
  sp.yaw_rate = pick(s.yaw_rate, kIgnoreYawRate);
  auto any = [](const std::array<float, 3>& v) {
    return std::any_of(v.begin(), v.end(), [](float x) { return !std::isnan(x); });
  };
  if ((m & kForceSet) && any(sp.acceleration)) {
    StatusText(4, "SET_POSITION_TARGET_LOCAL_NED force not supported", out, link);
    return;
  }
  if (!any(sp.position) && !any(sp.velocity) && !any(sp.acceleration)) {
    StatusText(4, "SET_POSITION_TARGET_LOCAL_NED invalid", out, link);
    return;
  }
  if (s.coordinate_frame == mav::kFrameBodyNed) {
    // Velocity turned by the heading only; acceleration by the whole attitude; no position.
    const float psi = Yaw(state_.q), c = std::cos(psi), n = std::sin(psi);
    const auto v = sp.velocity;
    sp.velocity = {c * v[0] - n * v[1], n * v[0] + c * v[1], v[2]};
    sp.acceleration = Rotate(state_.q, sp.acceleration);
    sp.position = {kNaN, kNaN, kNaN};
  }
  sp.received_s = t;
  last_setpoint_ = sp;
}

void Px4Endpoint::Handle(const Packet& p, double t, std::vector<Frame>* out, int link) {
  Encoder& encoder = links_.at(link).encoder;
  if (p.sysid == params_.sysid && p.compid == params_.compid) return;  // our own echo
  if (auto c = Decode<CommandLong>(p)) {
    if (c->target_system != params_.sysid ||
        (c->target_component != 0 && c->target_component != params_.compid)) {
      CommandAck ack;
      ack.command = c->command;
      ack.result = mav::kResultFailed;
      ack.target_system = p.sysid;
      ack.target_component = p.compid;
      out->push_back(encoder(ack));
      return;
    }
    CommandAck ack;
    ack.command = c->command;
    ack.result = HandleCommand(*c, t, out, link);
    ack.target_system = p.sysid;
    ack.target_component = p.compid;
    out->push_back(encoder(ack));
  } else if (auto m = Decode<mavlink::SetMode>(p)) {
    // PX4 turns SET_MODE into DO_SET_MODE and acks it as such.
    if (m->target_system != params_.sysid) return;
    CommandAck ack;
    ack.command = mav::kCmdDoSetMode;
    ack.result = SetMode(m->base_mode, static_cast<uint8_t>((m->custom_mode >> 16) & 0xFF),
                         static_cast<uint8_t>(m->custom_mode >> 24), t);
    ack.target_system = p.sysid;
    ack.target_component = p.compid;
    out->push_back(encoder(ack));
  } else if (auto s = Decode<SetPositionTargetLocalNed>(p)) {
    HandleSetpoint(*s, t, out, link);
  } else if (auto ts = Decode<Timesync>(p)) {
    if (ts->tc1 == 0) {  // a request: answer with our clock
      Timesync reply;
      reply.tc1 = static_cast<int64_t>(std::llround(t * 1e9));
      reply.ts1 = ts->ts1;
      reply.target_system = p.sysid;
      reply.target_component = p.compid;
      out->push_back(encoder(reply));
    }
  }
}

void Px4Endpoint::Tick(double t, const VehicleTelemetry& state,
                       std::span<std::vector<Frame>* const> outs) {
  if (outs.size() != links_.size()) {
    throw std::logic_error("Px4Endpoint::Tick: one output per link");
  }
  auto status_text = [&](uint8_t severity, const std::string& text) {
    for (int i = 0; i < link_count(); ++i) StatusText(severity, text, outs[i], i);
  };
  if (state_.landed && !state.landed) took_off_ = true;
  if (!state_.landed && state.landed) landed_since_ = t;
  state_ = state;
  if (armed_) {
    // Offboard loss: Hold for COM_FAIL_ACT_T, then COM_OBL_RC_ACT (FS checkModeFallback).
    if (intended_ == kModeOffboard) {
      if (StreamFresh(t)) {
        failsafe_ = false;
        nav_ = kModeOffboard;
      } else {
        const double lost_at =
            last_setpoint_ ? last_setpoint_->received_s + params_.com_of_loss_t : t;
        if (!failsafe_) status_text(4, "Failsafe activated: no offboard signal");
        failsafe_ = true;
        if (t < lost_at + params_.com_fail_act_t) {
          nav_ = kModeHold;
        } else {
          switch (params_.com_obl_rc_act) {
            case 0:
              nav_ = params_.manual_control ? kModePosctl : kModeRtl;
              break;
            case 1:
              nav_ = params_.manual_control ? kModeAltctl : kModeRtl;
              break;
            case 2:
              nav_ = params_.manual_control ? kModeManual : kModeRtl;
              break;
            case 3:
              nav_ = kModeRtl;
              break;
            case 4:
              nav_ = kModeLand;
              break;
            case 5:
              nav_ = kModeHold;
              break;
            default:  // 6 Terminate, 7 Disarm
              armed_ = false;
              break;
          }
        }
      }
    }
    // Auto-disarm: no takeoff within COM_DISARM_PRFLT, or landed for COM_DISARM_LAND.
    if (armed_ && state.landed &&
        ((!took_off_ && t - armed_at_ > params_.com_disarm_prflt) ||
         (took_off_ && t - landed_since_ > params_.com_disarm_land))) {
      armed_ = false;
      failsafe_ = false;
      status_text(6, "Disarmed by auto disarm");
    }
  } else {
    nav_ = intended_;
  }
  for (int i = 0; i < link_count(); ++i) {
    for (Stream& s : links_[i].streams) {
      if (s.interval <= 0 || t < s.next_due - kDueTolerance) continue;
      Emit(s.msgid, t, outs[i], i);
      // The next one an interval after this one was due (no drift), unless ticks are coarser.
      s.next_due += s.interval;
      if (s.next_due <= t + kDueTolerance) s.next_due = t + s.interval;
    }
  }
}

void Px4Endpoint::SendNow(uint32_t msgid, double t, const VehicleTelemetry& state,
                          std::vector<Frame>* out, int link) {
  state_ = state;
  Emit(msgid, t, out, link);
}

void Px4Endpoint::Emit(uint32_t msgid, double t, std::vector<Frame>* out, int link) {
  Encoder& encoder = links_.at(link).encoder;
  const auto boot_ms = static_cast<uint32_t>(std::llround(t * 1e3));
  switch (msgid) {
    case Heartbeat::kId: {
      Heartbeat hb;
      hb.type = mav::kTypeQuadrotor;
      hb.autopilot = mav::kAutopilotPx4;
      // CUSTOM_MODE_ENABLED always; SAFETY_ARMED; STABILIZE (16) whenever attitude is
      // controlled; GUIDED | AUTO (8 | 4) in auto modes; MANUAL_INPUT (64) in manual ones.
      uint8_t base = mav::kModeFlagCustomModeEnabled | 16;
      if (armed_) base |= mav::kModeFlagSafetyArmed;
      if (nav_.main == mav::kPx4MainAuto) base |= 8 | 4;
      if (nav_.main != mav::kPx4MainAuto && nav_.main != mav::kPx4MainOffboard) base |= 64;
      hb.base_mode = base;
      hb.custom_mode = nav_.custom_mode();
      hb.system_status =
          !armed_ ? mav::kStateStandby : (failsafe_ ? mav::kStateCritical : mav::kStateActive);
      out->push_back(encoder(hb));
      break;
    }
    case SysStatus::kId: {
      SysStatus s;
      const uint32_t sensors = 1 | 2 | 4 | 8 | 2048 | 16384 | 32768 | 2097152;  // no GPS, no RC
      s.onboard_control_sensors_present = sensors;
      s.onboard_control_sensors_enabled = sensors;
      s.onboard_control_sensors_health = sensors | (CanRun(intended_, t) ? 268435456u : 0u);
      out->push_back(encoder(s));
      break;
    }
    case SystemTime::kId: {
      SystemTime s;
      s.time_boot_ms = boot_ms;  // time_unix_usec 0: the simulator has no wall clock to give
      out->push_back(encoder(s));
      break;
    }
    case Attitude::kId: {
      const auto& q = state_.q;
      Attitude a;
      a.time_boot_ms = boot_ms;
      a.roll = std::atan2(2 * (q[0] * q[1] + q[2] * q[3]), 1 - 2 * (q[1] * q[1] + q[2] * q[2]));
      a.pitch = std::asin(std::clamp(2 * (q[0] * q[2] - q[3] * q[1]), -1.0f, 1.0f));
      a.yaw = Yaw(q);
      a.rollspeed = state_.rates_frd[0];
      a.pitchspeed = state_.rates_frd[1];
      a.yawspeed = state_.rates_frd[2];
      out->push_back(encoder(a));
      break;
    }
    case AttitudeQuaternion::kId: {
      AttitudeQuaternion a;
      a.time_boot_ms = boot_ms;
      a.q1 = state_.q[0];
      a.q2 = state_.q[1];
      a.q3 = state_.q[2];
      a.q4 = state_.q[3];
      a.rollspeed = state_.rates_frd[0];
      a.pitchspeed = state_.rates_frd[1];
      a.yawspeed = state_.rates_frd[2];
      out->push_back(encoder(a));
      break;
    }
    case LocalPositionNed::kId: {
      LocalPositionNed l;
      l.time_boot_ms = boot_ms;
      l.x = state_.position_ned[0];
      l.y = state_.position_ned[1];
      l.z = state_.position_ned[2];
      l.vx = state_.velocity_ned[0];
      l.vy = state_.velocity_ned[1];
      l.vz = state_.velocity_ned[2];
      out->push_back(encoder(l));
      break;
    }
    case PositionTargetLocalNed::kId: {
      const auto sp = setpoint();
      if (!sp) break;  // no offboard setpoint to report
      PositionTargetLocalNed p;
      p.time_boot_ms = boot_ms;
      p.coordinate_frame = mav::kFrameLocalNed;
      uint16_t mask = 0;
      auto put = [&](float v, float* field, uint16_t bit) {
        if (std::isnan(v)) {
          mask |= bit;
        } else {
          *field = v;
        }
      };
      put(sp->position[0], &p.x, kIgnoreX);
      put(sp->position[1], &p.y, kIgnoreY);
      put(sp->position[2], &p.z, kIgnoreZ);
      put(sp->velocity[0], &p.vx, kIgnoreVx);
      put(sp->velocity[1], &p.vy, kIgnoreVy);
      put(sp->velocity[2], &p.vz, kIgnoreVz);
      put(sp->acceleration[0], &p.afx, kIgnoreAx);
      put(sp->acceleration[1], &p.afy, kIgnoreAy);
      put(sp->acceleration[2], &p.afz, kIgnoreAz);
      put(sp->yaw, &p.yaw, kIgnoreYaw);
      put(sp->yaw_rate, &p.yaw_rate, kIgnoreYawRate);
      p.type_mask = mask;
      out->push_back(encoder(p));
      break;
    }
    case Timesync::kId: {
      Timesync ts;  // a request: tc1 = 0, ts1 = our clock [ns]
      ts.ts1 = static_cast<int64_t>(std::llround(t * 1e9));
      out->push_back(encoder(ts));
      break;
    }
    case ExtendedSysState::kId: {
      ExtendedSysState e;
      e.landed_state = state_.landed ? 1 : 2;  // ON_GROUND, IN_AIR
      out->push_back(encoder(e));
      break;
    }
  }
}

}  // namespace airpilot::mavlink
