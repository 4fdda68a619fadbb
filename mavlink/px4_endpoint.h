// The MAVLink side of a PX4 v1.14 vehicle, without the vehicle (the base of `airpilot sitl`):
// packets in -> Handle (commands, modes, arming, setpoints, TIMESYNC) -> replies out;
// the vehicle's state -> Tick (offboard loss and PX4's failsafe, auto-disarm, the streams at
// their rates) -> telemetry out; setpoint() -> the vehicle's controller.
// PX4's frames throughout: NED positions and velocities, FRD body rates, q rotating FRD to NED.
// Rules and their sources: reference/mavlink-offboard.md §4-§6 (docs/mavlink.md, "The PX4
// endpoint", lists where this differs from PX4).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mavlink/codec.h"

namespace airpilot::mavlink {

// A PX4 flight mode: main mode and sub mode (custom_mode = main << 16 | sub << 24).
struct Px4Mode {
  uint8_t main = mav::kPx4MainAuto;
  uint8_t sub = mav::kPx4AutoLoiter;
  uint32_t custom_mode() const { return mav::Px4CustomMode(main, sub); }
  bool operator==(const Px4Mode&) const = default;
};
constexpr Px4Mode kModeOffboard{mav::kPx4MainOffboard, 0};
constexpr Px4Mode kModePosctl{mav::kPx4MainPosctl, 0};
constexpr Px4Mode kModeAltctl{mav::kPx4MainAltctl, 0};
constexpr Px4Mode kModeManual{mav::kPx4MainManual, 0};
constexpr Px4Mode kModeHold{mav::kPx4MainAuto, mav::kPx4AutoLoiter};
constexpr Px4Mode kModeTakeoff{mav::kPx4MainAuto, mav::kPx4AutoTakeoff};
constexpr Px4Mode kModeLand{mav::kPx4MainAuto, mav::kPx4AutoLand};
constexpr Px4Mode kModeRtl{mav::kPx4MainAuto, mav::kPx4AutoRtl};
std::string Px4ModeName(const Px4Mode& m);  // "OFFBOARD", "AUTO.LOITER", ...

// What the vehicle reports, in PX4's frames.
struct VehicleTelemetry {
  std::array<float, 3> position_ned{};  // [m]
  std::array<float, 3> velocity_ned{};  // [m/s]
  std::array<float, 4> q{1, 0, 0, 0};   // w, x, y, z: body FRD -> NED
  std::array<float, 3> rates_frd{};     // [rad/s]
  bool landed = true;
};

// An accepted offboard setpoint as PX4 publishes it: every ignored field NaN, body-frame
// velocities (frame 8) already turned by the heading at receipt, so always local NED here.
struct OffboardSetpoint {
  std::array<float, 3> position{};
  std::array<float, 3> velocity{};
  std::array<float, 3> acceleration{};
  float yaw = 0;
  float yaw_rate = 0;
  double received_s = 0;
};

// The stream set and default rates of one of PX4's MAVLink links (reference §6.4).
enum class LinkMode {
  kOnboard,  // PX4's onboard (API) link, -m onboard: LOCAL_POSITION_NED 30 Hz, ATTITUDE 100 Hz
  kNormal,   // PX4's normal (GCS) link, -m normal: LOCAL_POSITION_NED 1 Hz, ATTITUDE 15 Hz
  // What PX4 SITL's GCS link on 14550 carries: normal, plus the `mavlink stream -r 50` of
  // SITL's start-up script for LOCAL_POSITION_NED, ATTITUDE, ATTITUDE_QUATERNION and
  // POSITION_TARGET_LOCAL_NED.
  kSitlGcs,
};

// One vehicle (commander: arming, modes, the offboard setpoint, failsafe) seen over one or more
// links, each with its own stream set, rates, SET_MESSAGE_INTERVAL and sequence numbers, as
// PX4's mavlink instances are. A command on any link acts on the one vehicle; its ACK goes back
// on that link. Link 0 is the one of Params; AddLink adds the others.
class Px4Endpoint {
 public:
  struct Params {
    uint8_t sysid = 1;            // MAV_SYS_ID
    uint8_t compid = 1;           // MAV_COMP_ID
    bool onboard_link = true;     // the stream rates of PX4's onboard (API) link, else its GCS link
    double com_of_loss_t = 1.0;   // COM_OF_LOSS_T [s]
    int com_obl_rc_act = 0;       // COM_OBL_RC_ACT: 0 Position .. 7 Disarm
    double com_fail_act_t = 5.0;  // COM_FAIL_ACT_T [s] in Hold before the failsafe action
    double com_disarm_prflt = 10.0;  // COM_DISARM_PRFLT [s]
    double com_disarm_land = 2.0;    // COM_DISARM_LAND [s]
    bool manual_control = false;     // an RC or joystick: Position/Altitude/Manual can run
  };
  explicit Px4Endpoint(const Params& params);

  // A further link with `mode`'s streams; returns its index (1, 2, ...).
  int AddLink(LinkMode mode);
  int link_count() const { return static_cast<int>(links_.size()); }

  // One packet received on `link` at time t [s since boot]; replies (for that link) are
  // appended to out.
  void Handle(const Packet& p, double t, std::vector<Frame>* out, int link = 0);
  // The vehicle's state at time t: failsafe and auto-disarm, then every stream that is due on
  // every link; outs[i] takes link i's frames (STATUSTEXT goes to every link). A stream is due
  // from 1 us before its time on, so that ticks at a simulator's physics steps, whose clock
  // adds up in floating point, meet every multiple of their period.
  void Tick(double t, const VehicleTelemetry& state, std::span<std::vector<Frame>* const> outs);
  // The same for a vehicle with one link.
  void Tick(double t, const VehicleTelemetry& state, std::vector<Frame>* out) {
    std::vector<Frame>* outs[] = {out};
    Tick(t, state, outs);
  }

  bool armed() const { return armed_; }
  const Px4Mode& intended_mode() const { return intended_; }
  const Px4Mode& mode() const { return nav_; }  // what runs (and HEARTBEAT reports)
  bool in_failsafe() const { return failsafe_; }
  // The setpoint the vehicle follows: only while OFFBOARD runs.
  std::optional<OffboardSetpoint> setpoint() const;
  // A stream's interval [s] on `link`; 0 = off.
  double StreamInterval(uint32_t msgid, int link = 0) const;
  uint8_t sysid() const { return params_.sysid; }
  // Sends the message msgid (a stream's: LOCAL_POSITION_NED, ATTITUDE, ...) at once with
  // `state`, outside its stream's schedule: for a vehicle whose state jumped (the gym's reset).
  void SendNow(uint32_t msgid, double t, const VehicleTelemetry& state, std::vector<Frame>* out,
               int link = 0);
  // Sends m from this vehicle (its ids and `link`'s sequence): for extensions built around it.
  template <class M>
  void Reply(const M& m, std::vector<Frame>* out, int link = 0) {
    out->push_back(links_.at(link).encoder(m));
  }

 private:
  struct Stream {
    uint32_t msgid;
    double default_interval;
    double interval;
    double next_due;
  };
  struct LinkState {
    Encoder encoder;
    std::vector<Stream> streams;
  };
  bool StreamFresh(double t) const;
  bool CanRun(const Px4Mode& m, double t) const;
  uint8_t HandleCommand(const CommandLong& c, double t, std::vector<Frame>* out, int link);
  uint8_t SetMode(uint8_t base_mode, uint8_t main, uint8_t sub, double t);
  void HandleSetpoint(const SetPositionTargetLocalNed& s, double t, std::vector<Frame>* out,
                      int link);
  void Emit(uint32_t msgid, double t, std::vector<Frame>* out, int link);
  void StatusText(uint8_t severity, const std::string& text, std::vector<Frame>* out, int link);
  Stream* FindStream(uint32_t msgid, int link);

  Params params_;
  std::vector<LinkState> links_;
  bool armed_ = false;
  double armed_at_ = 0;
  bool took_off_ = false;
  double landed_since_ = 0;
  Px4Mode intended_ = kModeHold;
  Px4Mode nav_ = kModeHold;
  bool failsafe_ = false;
  std::optional<OffboardSetpoint> last_setpoint_;
  VehicleTelemetry state_;
};

}  // namespace airpilot::mavlink
