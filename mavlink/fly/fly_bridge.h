// FlyBridge: `airpilot fly`'s flight over one link, the way MAVSDK's and MAVROS's offboard
// examples fly PX4: its HEARTBEAT (MAV_AUTOPILOT_PX4: its system id is taken) ->
// SET_MESSAGE_INTERVAL (LOCAL_POSITION_NED, ATTITUDE) -> velocity setpoints streamed for more
// than a second -> DO_SET_MODE OFFBOARD -> arming (only when asked; else a pilot arms) -> the
// controller at the agent rate on the telemetry (FlyControl) -> the leg's end (a mission's
// waypoints: a leg each, the next chosen by planning::NextWaypoint as `airpilot mission` does)
// -> AUTO.LOITER (or AUTO.LAND); the flight recorded as a Trajectory with its setpoints. Safety:
// leaving the arena, stale telemetry or a non-finite action stop the controller, send zero
// velocity, then ask for the hold; a vehicle that leaves OFFBOARD or disarms (a pilot took over) is
// left alone; a signal asks for the hold at once; a link without HEARTBEAT is lost. A refused
// command (COMMAND_ACK not ACCEPTED) ends the flight. The wall clock paces the stream; the
// vehicle's clock (time_boot_ms) paces the controller.
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "agents/baselines/controller.h"
#include "agents/planning/path_tools.h"
#include "common/stop_token.h"
#include "envs/leg_metrics.h"
#include "envs/task_params.h"
#include "envs/trajectory.h"
#include "mavlink/fly/fly_control.h"
#include "mavlink/link.h"

namespace airpilot::mavlink {

struct FlyParams {
  TaskParams task;                                   // the env's: arena, agent rate, modes, legs
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // m, ENU in the arena
  // A mission's waypoints (ENU in the arena, the start first; `target` is waypoints[1]), flown
  // leg by leg as `airpilot mission` flies them (planning::NextWaypoint); empty: one leg.
  std::vector<Eigen::Vector3d> waypoints;
  planning::SetpointMode setpoint_mode = planning::SetpointMode::kReach;
  double acceptance_radius = 0.15;                   // m (reach)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the local frame's origin in the arena
  double stream_hz = 50.0;                // setpoints outside the controller, telemetry asked for
  bool arm = false;                       // arm it; else wait for a pilot to arm
  bool land = false;                      // end in AUTO.LAND instead of AUTO.LOITER
  bool sitl_reset = false;                // the gym's extension: the drone put at task.start first
  double link_timeout_s = 3.0;            // no HEARTBEAT for this long: the link is lost
  double telemetry_timeout_s = 0.5;       // no LOCAL_POSITION_NED / ATTITUDE for this long: stop
  double arm_timeout_s = 60.0;            // waiting for a pilot to arm
  double stream_before_offboard_s = 1.2;  // PX4 wants more than a second of setpoints
  double command_timeout_s = 0.5;         // per try, waiting for COMMAND_ACK
  int command_tries = 4;                  // TEMPORARILY_REJECTED and timeouts are retried
  double zero_velocity_s = 0.5;           // after a stop, before the hold is asked for
  double keep_alive_s = 0.4;  // a setpoint resent when the controller sent none this long (> 2 Hz)
};

// How the flight went; exit code 0 only when completed.
struct FlyReport {
  bool completed = false;        // the leg flown to its end and the vehicle holding (or landing)
  std::string stopped;           // why not, naming the cause (a refused command and its result)
  std::vector<LegMetrics> legs;  // each leg (a mission's: one per waypoint), also when cut short
  // The flight from telemetry: one sample per agent period, the first at the first leg's start
  // (time from the vehicle's time_boot_ms; motors and wind are not measured: NaN).
  Trajectory trajectory;
  // Per sample, the setpoint sent on it (ENU: velocity m/s, or position m with
  // position_setpoints; then the yaw in rad); NaN for the last sample, on which none was sent.
  std::vector<Eigen::Vector4d> setpoints;
  bool position_setpoints = false;
  // A mission: settled at its last waypoint; the time until it entered the goal's tolerance for
  // good (else the flight's time), the waypoints after the start sent as the target.
  bool reached_goal = false;
  double time_s = 0.0;
  int waypoints_sent = 0;
  int sysid = 0;     // the vehicle's
  std::string mode;  // its last reported mode
  uint64_t heartbeats = 0, telemetry = 0, setpoints_sent = 0, commands_sent = 0;
  // The leg's samples (its start and each control step) judged on a mocap ground truth: an
  // ODOMETRY with estimator_type MAV_ESTIMATOR_TYPE_MOCAP stamped within kMocapMatchUs of the
  // step's LOCAL_POSITION_NED (its position, velocity, attitude for the metrics and the
  // trajectory; the largest tilt of the mocap samples since the previous step); the others on
  // the telemetry. The controller always sees the telemetry.
  int mocap_samples = 0, telemetry_samples = 0;
  std::string MetricsSource() const {
    return mocap_samples == 0 ? "telemetry" : telemetry_samples == 0 ? "mocap" : "mixed";
  }
  uint64_t mocap = 0;             // ODOMETRY (MOCAP) received
  std::vector<double> latency_s;  // per control step: LOCAL_POSITION_NED received -> setpoint sent
  double wall_s = 0.0;
};

class FlyBridge {
 public:
  // An ODOMETRY (MOCAP) judges a step when stamped this close to its time_boot_ms (its ms).
  static constexpr int64_t kMocapMatchUs = 500;
  // `stop` is read between packets: non-zero (a signal number) ends the flight with the hold.
  // `log` gets one line per step of the protocol and each STATUSTEXT (for stderr).
  FlyBridge(const FlyParams& params, Link& link, agents::Controller& controller,
            const StopToken& stop, std::function<void(const std::string&)> log);
  FlyReport Run();

 private:
  struct Stop {
    std::string reason;
    bool hold;  // zero velocity, then the hold (else: leave the vehicle alone)
  };
  double Now() const;
  void Poll(double wait_s);
  void Handle(const Packet& p);
  void SendSetpoint();
  void SendHeartbeat();
  uint8_t Command(uint16_t command, const std::array<float, 7>& params, const std::string& what);
  void RequireAccepted(uint16_t command, const std::array<float, 7>& params,
                       const std::string& what);
  void WaitUntil(const std::function<bool()>& done, double timeout_s, const std::string& what,
                 bool hold);
  void Hold(bool zero_velocity);
  void FlyLeg();
  // The step's ground truth (ODOMETRY MOCAP at the telemetry's time) and the period's largest
  // tilt among the mocap samples since the previous step (else the truth's own tilt); counts
  // the sample's source; samples before the truth's are dropped.
  struct Judged {
    disturbances::Measurement state;
    double max_tilt_deg;
  };
  std::optional<Judged> JudgeStep();
  void RecordSample(const disturbances::Measurement& meas);

  FlyParams params_;
  Link& link_;
  agents::Controller& controller_;
  const StopToken& stop_;
  std::function<void(const std::string&)> log_;
  Encoder encoder_;
  FlyControl control_;
  FlyReport report_;
  std::chrono::steady_clock::time_point t0_;

  bool have_vehicle_ = false;
  uint8_t sysid_ = 0, compid_ = 0;
  uint32_t mode_ = 0;
  bool armed_ = false;
  double heartbeat_at_ = 0;
  uint64_t heartbeat_count_ = 0;
  std::optional<LocalPositionNed> position_;
  std::optional<Attitude> attitude_;
  double position_at_ = 0, attitude_at_ = 0;
  uint64_t position_count_ = 0, attitude_count_ = 0;
  std::deque<Odometry> mocap_;  // ODOMETRY (MOCAP) since the previous step's, oldest first
  std::optional<uint16_t> pending_command_;
  std::optional<uint8_t> ack_result_;

  SetPositionTargetLocalNed setpoint_;
  bool streaming_ = false;
  double stream_period_ = 0.02;
  double setpoint_at_ = -1e9, heartbeat_sent_at_ = -1e9;
  bool watch_link_ = false, watch_telemetry_ = false, watch_mode_ = false, watch_stop_ = true;
  uint32_t leg_start_ms_ = 0;  // the vehicle's time_boot_ms at the first leg's start
  bool offboard_asked_ = false, leg_begun_ = false, hold_tried_ = false;
};

std::string MavResultName(uint8_t result);  // "ACCEPTED", "DENIED", ... or the number

}  // namespace airpilot::mavlink
