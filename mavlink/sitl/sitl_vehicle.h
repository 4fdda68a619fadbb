// The gym's drone as a PX4 vehicle (the core of `airpilot sitl`, not yet a command): packets ->
// Px4Endpoint; each agent period the running mode -> a setpoint (NED -> ENU) -> Drone::Step
// (the cascade, rotors, MuJoCo, disturbances) -> the measured state (ENU/FLU -> NED/FRD) ->
// Px4Endpoint::Tick -> telemetry frames. Time is the drone's simulated time.
// How each mode is flown (simpler than PX4's flight tasks; docs/mavlink.md):
//   OFFBOARD: the setpoint's position if given, else its velocity (an ignored axis 0), and its
//     yaw if given (else the heading held); yaw_rate and acceleration are not followed.
//   AUTO.LOITER, POSCTL, ALTCTL, MANUAL, and disarmed: hold the position where the mode began.
//   AUTO.TAKEOFF: climb to kTakeoffAltitude (MIS_TAKEOFF_ALT) above home and hold there.
//   AUTO.LAND: descend at kLandSpeed (MPC_LAND_SPEED) where it is, until landed.
//   AUTO.RTL: fly to above home at its altitude, then land.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "envs/drone.h"
#include "mavlink/px4_endpoint.h"

namespace airpilot::mavlink {

class SitlVehicle {
 public:
  static constexpr double kTakeoffAltitude = 2.5;  // m, MIS_TAKEOFF_ALT
  static constexpr double kLandSpeed = 0.7;        // m/s, MPC_LAND_SPEED
  static constexpr double kLandedHeight = 0.05;    // m above home: on the ground

  // `drone` is reset and hovering at `home` (ENU: the ground under it, or the gym's start in the
  // air); home is the local frame's origin, as PX4's EKF origin is.
  SitlVehicle(std::unique_ptr<Drone> drone, const Px4Endpoint::Params& params,
              const Eigen::Vector3d& home, uint64_t seed = 0);

  // The gym's extension, what PX4 SITL cannot do: COMMAND_LONG kCmdResetEpisode puts the drone
  // back, at rest and hovering, at (param1, param2, param3) m NED from home (NaN: home's; a
  // position on the floor stands there), keeping its arming and mode; ACCEPTED, followed at once
  // by LOCAL_POSITION_NED, ATTITUDE and ATTITUDE_QUATERNION of the new state. Every other
  // packet goes to the endpoint.
  static constexpr uint16_t kCmdResetEpisode = 31010;  // MAV_CMD_USER_1
  void Handle(const Packet& p, std::vector<Frame>* out);
  // The message msgid (HEARTBEAT or a stream's) at once, from the current state.
  void SendNow(uint32_t msgid, std::vector<Frame>* out);
  // One agent period of the drone, then the endpoint's tick (failsafe, streams).
  DroneStepResult Step(std::vector<Frame>* out);

  // The vehicle's clock [s since boot]: the drone's time, which a reset sets back to 0, plus the
  // time flown before the resets (PX4's time_boot_ms never goes back).
  double time() const { return time_offset_ + drone_->time(); }
  const Px4Endpoint& endpoint() const { return endpoint_; }
  const Drone& drone() const { return *drone_; }
  VehicleTelemetry Telemetry() const;  // the measured state in PX4's frames, from home

 private:
  void FlyMode();

  std::unique_ptr<Drone> drone_;
  Px4Endpoint endpoint_;
  Eigen::Vector3d home_;
  Eigen::Vector3d hold_;  // ENU, where the current hold began
  double hold_yaw_ = 0;   // ENU
  Px4Mode flown_;         // the mode the hold belongs to
  bool flown_armed_ = false;
  Rng rng_;  // the drone's per-episode randomisation at a reset
  double time_offset_ = 0;
};

}  // namespace airpilot::mavlink
