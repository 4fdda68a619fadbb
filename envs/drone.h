// Drone: setpoint (velocity or position, ENU) -> PX4-like cascade at its rates -> rotor model
// with motor noise -> MuJoCo physics with drag and wind -> true and measured state. One mjData;
// a private copy of the model only when its mass or inertia must differ. Knows no task.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/rng.h"
#include "envs/control/cascade.h"
#include "envs/control/cascade_params.h"
#include "envs/control/motor_model.h"
#include "envs/disturbances/disturbance_params.h"
#include "envs/disturbances/domain_randomisation.h"
#include "envs/disturbances/motor_noise.h"
#include "envs/disturbances/sensor_model.h"
#include "envs/disturbances/wind_model.h"
#include "envs/env_config.h"
#include "envs/quadrotor_model.h"

namespace airpilot {

// Everything of the drone that changes while it flies, apart from mjData: copied to save and
// restore, which is what makes replay exact.
struct DroneState {
  DroneState(const control::Cascade& c, const control::MotorModel& m) : cascade(c), motors(m) {}
  control::Cascade cascade;
  control::MotorModel motors;
  disturbances::WindModel wind;
  disturbances::SensorModel sensors;
  disturbances::MotorNoise motor_noise;
  disturbances::PhysicalScales scales;    // this episode's randomisation draw
  disturbances::Measurement measurement;  // latest, what the agent and cascade see
  // One stream per source of randomness of the drone itself (the per-episode randomisation
  // draws from the caller's stream, see Reset).
  Rng wind_rng, sensor_rng, motor_rng;
  Eigen::Vector3d wind_velocity = Eigen::Vector3d::Zero();      // m/s, ENU, last physics step
  Eigen::Vector3d velocity_setpoint = Eigen::Vector3d::Zero();  // m/s, ENU
  Eigen::Vector3d position_setpoint = Eigen::Vector3d::Zero();  // m, ENU (position setpoints)
  bool diverged = false;

  // Every member: the drone's part of an env's checkpoint (envs/drone_env.h WriteState, through
  // common/binary_io.h Field); list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.cascade, s.motors, s.wind, s.sensors, s.motor_noise, s.scales, s.measurement,
          s.wind_rng, s.sensor_rng, s.motor_rng, s.wind_velocity, s.velocity_setpoint,
          s.position_setpoint, s.diverged);
  }
};

// What the physics steps of one agent step leave for a task to judge.
struct DroneStepResult {
  double energy_j = 0.0;      // rotor shaft work
  double max_tilt_deg = 0.0;  // over the steps
  int contact_geom = -1;      // a world geom the drone touched (the first seen), or -1
  bool diverged = false;      // the physics went non-finite or MuJoCo warned (sticky)
};

// setpoint -> cascade -> rotors -> MuJoCo sub-steps -> DroneStepResult + true / measured state.
class Drone {
 public:
  // Reads the model, cascade and disturbance sections; `step_rate_hz` is the rate of Step (the
  // agent's), a whole divisor of the physics rate (ValidateRates checks it).
  Drone(std::shared_ptr<const QuadrotorModel> model, const ModelParams& model_params,
        const control::CascadeParams& cascade, const disturbances::DisturbanceParams& dist,
        double step_rate_hz);
  ~Drone();
  Drone(const Drone&) = delete;
  Drone& operator=(const Drone&) = delete;

  // Seeds the wind, sensor and motor streams (streams 1, 2, 3 of `seed`).
  void Seed(uint64_t seed);
  // Hovering at `position` (ENU, m) in the hover keyframe's attitude, at rest, motors at hover;
  // this episode's mass / inertia / motor draw comes from `randomisation_rng`.
  void Reset(const Eigen::Vector3d& position, Rng& randomisation_rng);
  // Setpoints for the cascade (ENU, yaw in rad ENU); held until the next one.
  void SetVelocitySetpoint(const Eigen::Vector3d& velocity, double yaw);
  void SetPositionSetpoint(const Eigen::Vector3d& position, double yaw);
  // Motors cut (commanded to zero, the rotors spinning down by the motor model, the cascade held
  // reset as PX4's controllers are while disarmed) or given the cascade's commands again: what a
  // disarmed PX4 vehicle does (mavlink/sitl). Not part of DroneState: no env cuts its motors, so
  // a checkpoint never holds it.
  void SetMotorsCut(bool cut) { motors_cut_ = cut; }
  bool motors_cut() const { return motors_cut_; }
  // A position setpoint with PX4's velocity feed-forward (m/s, ENU), for moving references.
  void SetPositionSetpoint(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity_ff,
                           double yaw);
  // The physics steps of one agent step (stops early once diverged).
  DroneStepResult Step();
  // Step() of n drones (1 to kMaxTogether) at once, physics step by physics step and, within
  // one, stage by stage across the drones: each computes exactly what its own Step() would, but
  // the short chains of dependent arithmetic of several drones' cascades run side by side in the
  // CPU, where one drone's would leave it waiting (docs/performance.md, 2026-12-22).
  static constexpr int kMaxTogether = 8;
  static void StepTogether(Drone* const* drones, DroneStepResult* results, int n);

  // Copies of mjData's changing part (time, qpos, qvel, act, qacc_warmstart, ctrl) and back;
  // after Restore, SaveData gives back exactly `mj` (the derived quantities recomputed).
  void SaveData(std::vector<mjtNum>& mj) const;
  void Restore(const DroneState& state, const std::vector<mjtNum>& mj);

  // True state (ENU / FLU, SI).
  Eigen::Vector3d position() const;
  Eigen::Vector3d velocity() const;
  Eigen::Quaterniond attitude() const;  // body FLU -> world ENU
  double tilt_deg() const;
  double time() const { return data_->time; }
  // What the sensors report (noise, latency), as the cascade sees it.
  const disturbances::Measurement& measurement() const { return state_.measurement; }

  const DroneState& state() const { return state_; }
  const QuadrotorModel& quadrotor_model() const { return *model_; }
  const mjModel* mj_model() const { return m_; }
  const mjData* data() const { return data_; }
  mjData* mutable_data() { return data_; }  // for tests that inject faults
  int physics_steps_per_step() const { return physics_per_step_; }

 private:
  void ApplyScalesToModel();
  // The stages of one physics step, which StepTogether takes across the drones: mj_step1, then
  // the truth, wind and sensors -> vehicle_; the cascade's update; its motor commands -> the
  // rotor model's speeds; those and the drag -> MuJoCo's controls and applied force, with the
  // energy and tilt summed into the agent step's; mj_step2.
  void SensePhysicsStep();
  void SpinRotors();
  void ApplyRotorForces(double& energy_j, double& min_cos_tilt);
  disturbances::Measurement ReadTruth() const;
  bool StateIsFinite() const;
  int TouchedWorldGeom() const;  // -1 if none

  std::shared_ptr<const QuadrotorModel> model_;
  ModelParams model_params_;
  control::CascadeParams cascade_params_;
  disturbances::DisturbanceParams dist_;
  // The shared model, or this drone's own copy when mass or inertia differ from the file (mass
  // set or per-episode randomisation): only body mass and inertia ever change in a copy.
  const mjModel* m_ = nullptr;
  mjModel* own_model_ = nullptr;
  mjData* data_ = nullptr;
  DroneState state_;
  // From SensePhysicsStep to ApplyRotorForces: the truth and the cascade's view of it (NED/FRD).
  disturbances::Measurement truth_;
  control::VehicleState vehicle_;
  bool motors_cut_ = false;
  int physics_per_step_ = 20;
  double physics_dt_ = 0.002;
  double nominal_mass_ = 1.5;
  Eigen::Vector3d nominal_inertia_ = Eigen::Vector3d::Zero();
  control::RotorParams nominal_rotor_;
};

}  // namespace airpilot
