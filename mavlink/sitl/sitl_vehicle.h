// The gym's drone as a PX4 vehicle (the core of `airpilot sitl`): packets (on one or more links)
// -> Px4Endpoint; each physics step the running mode -> a setpoint (NED -> ENU) -> one
// Drone::Step of one physics step (the cascade, rotors, MuJoCo, disturbances) -> the measured
// state (ENU/FLU -> NED/FRD) -> Px4Endpoint::Tick -> the telemetry due at that step, on every
// link, at the streams' own rates (up to the physics rate). Time is the drone's simulated time.
// How each mode is flown (simpler than PX4's flight tasks; docs/mavlink.md):
//   OFFBOARD: the setpoint's position if given, else its velocity (an ignored axis 0), and its
//     yaw if given (else the heading held); yaw_rate and acceleration are not followed.
//   AUTO.LOITER, POSCTL, ALTCTL, MANUAL: hold the position where the mode began.
//   Disarmed: the motors cut (Drone::SetMotorsCut), as PX4's; in the air it falls.
//   AUTO.TAKEOFF: climb to kTakeoffAltitude (MIS_TAKEOFF_ALT) above home and hold there.
//   AUTO.LAND: descend at kLandSpeed (MPC_LAND_SPEED) where it is, until landed.
//   AUTO.RTL: fly to above home at its altitude, then land.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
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
  // air); home is the local frame's origin, as PX4's EKF origin is. The drone steps one physics
  // step per Step (built with step_rate_hz = its physics rate: MakeDrone); an agent period
  // (Step) is the physics steps of 1 / agent_rate_hz.
  SitlVehicle(std::unique_ptr<Drone> drone, const Px4Endpoint::Params& params,
              const Eigen::Vector3d& home, double agent_rate_hz, uint64_t seed = 0);
  // A Drone for this vehicle: one physics step per Drone::Step.
  static std::unique_ptr<Drone> MakeDrone(std::shared_ptr<const QuadrotorModel> model,
                                          const ModelParams& model_params,
                                          const control::CascadeParams& cascade,
                                          const disturbances::DisturbanceParams& dist);

  // A further link (`airpilot sitl --gcs`); its index for Handle, SendNow and the outputs.
  int AddLink(LinkMode mode) { return endpoint_.AddLink(mode); }
  int link_count() const { return endpoint_.link_count(); }

  // The gym's extension, what PX4 SITL cannot do: COMMAND_LONG kCmdResetEpisode puts the drone
  // back, at rest and hovering, at (param1, param2, param3) m NED from home (NaN: home's; a
  // position on the floor stands there), keeping its arming and mode; ACCEPTED, followed at once
  // by LOCAL_POSITION_NED, ATTITUDE and ATTITUDE_QUATERNION of the new state. Every other
  // packet goes to the endpoint.
  static constexpr uint16_t kCmdResetEpisode = 31010;  // MAV_CMD_USER_1
  // The ACK (and the new state) go back on `link`, the one p came from.
  void Handle(const Packet& p, std::vector<Frame>* out, int link = 0);
  // The message msgid (HEARTBEAT or a stream's) at once on `link`, from the current state.
  void SendNow(uint32_t msgid, std::vector<Frame>* out, int link = 0);
  // One physics step of the drone in the running mode, then the endpoint's tick (failsafe, the
  // streams due); outs[i] takes link i's frames.
  DroneStepResult SubStep(std::span<std::vector<Frame>* const> outs);
  // One agent period: its physics steps, each with its tick (energy summed, tilt the largest).
  DroneStepResult Step(std::span<std::vector<Frame>* const> outs);
  // The same for a vehicle with one link.
  DroneStepResult SubStep(std::vector<Frame>* out) {
    std::vector<Frame>* outs[] = {out};
    return SubStep(outs);
  }
  DroneStepResult Step(std::vector<Frame>* out) {
    std::vector<Frame>* outs[] = {out};
    return Step(outs);
  }
  // The gym's mocap ground truth (`airpilot sitl --mocap`, docs/mavlink.md): after every
  // physics step (and at a reset) ODOMETRY with estimator_type MAV_ESTIMATOR_TYPE_MOCAP on every
  // link, carrying the drone's TRUE state (not the sensors'): position from home and velocity in
  // MAV_FRAME_LOCAL_NED, attitude body FRD -> NED, body rates in MAV_FRAME_BODY_FRD, stamped with
  // the vehicle's time at the step's end (time_usec). What a motion-capture system forwarding its
  // pose gives a lab's real drone.
  void set_mocap(bool on) { mocap_ = on; }
  Odometry Mocap() const;  // the true state as that ODOMETRY
  int steps_per_period() const { return steps_per_period_; }
  double physics_dt() const;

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
  int steps_per_period_ = 1;
  bool mocap_ = false;
};

}  // namespace airpilot::mavlink
