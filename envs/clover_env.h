// CloverEnv: action (gains, velocity or position) -> setpoint -> PX4-like cascade at its rates ->
// rotor model -> MuJoCo physics with drag and wind -> observation, reward, leg metrics, flags.
// One drone, one mjData; a private copy of the model only when its mass or inertia must differ.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <vector>

#include "common/rng.h"
#include "envs/clover_model.h"
#include "envs/control/cascade.h"
#include "envs/control/motor_model.h"
#include "envs/core/env.h"
#include "envs/disturbances/domain_randomisation.h"
#include "envs/disturbances/motor_noise.h"
#include "envs/disturbances/sensor_model.h"
#include "envs/disturbances/wind_model.h"
#include "envs/env_config.h"
#include "envs/gain_law.h"
#include "envs/leg_metrics.h"

namespace airpilot {

// Bits of StepInfo::flags.
enum StepFlag : uint32_t {
  kActionClipped = 1u << 0,  // a finite action component was outside its range and was clipped
  kActionInvalid = 1u << 1,  // a non-finite action component was replaced (by 0 / hold)
  kDiverged = 1u << 2,       // the physics went non-finite: the episode is truncated
  kCrashed = 1u << 3,        // contact of the drone with the world, or tilt past crash_tilt
  kOutOfBounds = 1u << 4,    // left the arena
  kSettled = 1u << 5,        // the current leg settled on this step
  kLegDone = 1u << 6,        // StepInfo::leg holds a finished leg
};

struct StepInfo {
  uint32_t flags = 0;
  LegMetrics leg;               // valid when flags & kLegDone
  double episode_return = 0.0;  // so far (the whole episode's when it ended)
  int episode_length = 0;       // agent steps so far
};

// Terminated on a crash or out of bounds (no bootstrap); truncated at the time limit or on
// diverged physics (bootstrap from the final observation).
using core::StepResult;

// Everything of an env that changes while it runs, apart from mjData: copied to save and
// restore, which is what makes replay exact.
struct CloverEnvState {
  CloverEnvState(const control::Cascade& c, const control::MotorModel& m) : cascade(c), motors(m) {}
  control::Cascade cascade;
  control::MotorModel motors;
  disturbances::WindModel wind;
  disturbances::SensorModel sensors;
  disturbances::MotorNoise motor_noise;
  disturbances::PhysicalScales scales;    // this episode's randomisation draw
  disturbances::Measurement measurement;  // latest, what the agent and cascade see
  // One stream per source of randomness (targets and randomisation, wind, sensors, motors).
  Rng rng, wind_rng, sensor_rng, motor_rng;
  LegTracker leg;
  Eigen::Vector3d error_integral = Eigen::Vector3d::Zero();     // m s, ENU
  double pe_integral = 0.0;                                     // m s, of the scalar PE
  Eigen::Vector3d wind_velocity = Eigen::Vector3d::Zero();      // m/s, ENU, last physics step
  PidGains gains;                                               // the gains in use (gains mode)
  Eigen::Vector3d velocity_setpoint = Eigen::Vector3d::Zero();  // m/s, ENU
  Eigen::Vector3d position_setpoint = Eigen::Vector3d::Zero();  // m, ENU (position mode)
  int episode_step = 0;
  int leg_index = 0;
  int episode_index = 0;
  double episode_return = 0.0;
  double total_energy_j = 0.0;
  bool diverged = false;
};

struct EnvSnapshot {
  std::optional<CloverEnvState> state;  // empty until the first Save
  std::vector<mjtNum> mj;               // time, qpos, qvel, act, qacc_warmstart, ctrl
};

class CloverEnv {
 public:
  // `config` must have passed validation (the config layer and ValidateRates); the constructor
  // still checks ValidateRates and throws std::invalid_argument naming the key.
  CloverEnv(std::shared_ptr<const CloverModel> model, const EnvConfig& config, uint64_t seed);
  ~CloverEnv();
  CloverEnv(const CloverEnv&) = delete;
  CloverEnv& operator=(const CloverEnv&) = delete;

  using Info = StepInfo;  // for core::VecEnv

  // Unbounded actions: the env clips or squashes them itself (TaskParams::action_squash).
  const core::EnvSpec& spec() const { return spec_; }
  int observation_size() const { return spec_.observation_size; }
  static constexpr int action_size() { return TaskParams::kActionSize; }

  // Seeds every stream of the env from one seed.
  void Seed(uint64_t seed);
  // Starts an episode (the RNG stream continues) and writes the first observation.
  void Reset(float* observation);
  // One agent step: `action` has action_size() values, `observation` receives the next one.
  StepResult Step(const float* action, float* observation);
  const StepInfo& info() const { return info_; }
  // Starts a new leg toward `target` from where the drone is now, without a reset (missions
  // steer through waypoints this way), and rewrites `observation` for it.
  void SetTarget(const Eigen::Vector3d& target, float* observation);
  // A geom of the world that the drone touched during the last Step (the first seen), or -1.
  int last_contact_geom() const { return last_contact_geom_; }

  void Save(EnvSnapshot& snapshot) const;
  void Restore(const EnvSnapshot& snapshot);
  // The same state through a binary stream (envs/env_state_io.cc), for checkpoints. ReadState
  // throws std::runtime_error on a truncated stream or one written by another build or model.
  void WriteState(std::ostream& out) const;
  void ReadState(std::istream& in);

  // True state, for metrics, trajectories and tests (ENU / FLU, SI).
  Eigen::Vector3d position() const;
  Eigen::Vector3d velocity() const;
  Eigen::Quaterniond attitude() const;  // body FLU -> world ENU
  double time() const { return data_->time; }
  double tilt_deg() const;
  const Eigen::Vector3d& target() const { return state_.leg.target(); }
  const CloverEnvState& state() const { return state_; }
  const control::CascadeOutputs& cascade_outputs() const { return state_.cascade.outputs(); }
  const EnvConfig& config() const { return config_; }
  const CloverModel& clover_model() const { return *model_; }
  const mjModel* mj_model() const { return m_; }
  mjData* mutable_data() { return data_; }  // for tests that inject faults
  int physics_steps_per_agent_step() const { return physics_per_agent_; }

 private:
  void ApplyEpisodeRandomisation();
  void ApplyScalesToModel();
  void StartLeg(const Eigen::Vector3d& target);
  Eigen::Vector3d DrawTarget();
  // What the physics steps of one agent step leave for the task to judge.
  struct PhysicsSummary {
    double energy_j = 0.0;      // rotor shaft work
    double max_tilt_deg = 0.0;  // over the steps
  };
  // Step's stages, in order: action -> setpoint; physics steps; task (flags, legs, reward).
  void ApplyAction(const float* action);
  PhysicsSummary PhysicsSteps();
  StepResult EvaluateTask(const PhysicsSummary& physics, double distance_before);
  void PhysicsStep(double& energy_j, double& min_cos_tilt);
  disturbances::Measurement ReadTruth() const;
  void UpdateErrorIntegral();
  void WriteObservation(float* observation) const;
  bool StateIsFinite() const;
  int TouchedWorldGeom() const;  // -1 if none
  bool OutsideArena(const Eigen::Vector3d& p) const;

  std::shared_ptr<const CloverModel> model_;
  EnvConfig config_;
  core::EnvSpec spec_;
  TaskParams task_;  // a copy for quick access
  // The config's mode strings, parsed once.
  ObservationSet observation_set_;
  ActionMode action_mode_;
  RewardVariant reward_variant_;
  // The shared model, or this env's own copy when mass or inertia differ from the file (mass set
  // or per-episode randomisation): only body mass and inertia ever change in a copy.
  const mjModel* m_ = nullptr;
  mjModel* own_model_ = nullptr;
  mjData* data_ = nullptr;
  CloverEnvState state_;
  StepInfo info_;
  int physics_per_agent_ = 20;
  double physics_dt_ = 0.002;
  double agent_dt_ = 0.04;
  double nominal_mass_ = 1.5;
  Eigen::Vector3d nominal_inertia_ = Eigen::Vector3d::Zero();
  control::RotorParams nominal_rotor_;
  bool use_tanh_ = false;
  int last_contact_geom_ = -1;  // of the last Step only: not part of the saved state
};

}  // namespace airpilot
