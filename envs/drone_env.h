// DroneEnv: action -> AirPilotTask (setpoint) -> Drone (cascade, rotors, MuJoCo physics,
// disturbances) -> AirPilotTask (reward, leg metrics, flags) -> observation. It composes the two
// and owns the env's interface (spec, seeding, save / restore, checkpoints).
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <vector>

#include "common/errors.h"
#include "envs/airpilot_task.h"
#include "envs/control/cascade.h"
#include "envs/core/env.h"
#include "envs/drone.h"
#include "envs/env_config.h"
#include "envs/quadrotor_model.h"

namespace airpilot {

// Terminated on a crash or out of bounds (no bootstrap); truncated at the time limit or on
// diverged physics (bootstrap from the final observation).
using core::StepResult;

// Everything of an env that changes while it runs, apart from mjData: copied to save and
// restore, which is what makes replay exact.
struct DroneEnvState {
  DroneState drone;
  AirPilotTaskState task;
};

struct EnvSnapshot {
  std::optional<DroneEnvState> state;  // empty until the first Save
  std::vector<mjtNum> mj;              // time, qpos, qvel, act, qacc_warmstart, ctrl
};

// action -> AirPilotTask -> Drone::Step -> AirPilotTask::Evaluate -> observation, StepResult.
class DroneEnv {
 public:
  // `config` must have passed validation (the config layer and ValidateRates); the constructor
  // still checks ValidateRates and throws BadInputError naming the key.
  DroneEnv(std::shared_ptr<const QuadrotorModel> model, const EnvConfig& config, uint64_t seed);
  DroneEnv(const DroneEnv&) = delete;
  DroneEnv& operator=(const DroneEnv&) = delete;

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
  // Step() of n envs (at most kStepsTogether) at once, their drones in lockstep
  // (Drone::StepTogether): the same numbers as n calls of Step(), in less time.
  static constexpr int kStepsTogether = Drone::kMaxTogether;
  static void StepTogether(DroneEnv* const* envs, const float* const* actions,
                           float* const* observations, StepResult* results, int n);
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
  Eigen::Vector3d position() const { return drone_.position(); }
  Eigen::Vector3d velocity() const { return drone_.velocity(); }
  Eigen::Quaterniond attitude() const { return drone_.attitude(); }  // body FLU -> world ENU
  double time() const { return drone_.time(); }
  double tilt_deg() const { return drone_.tilt_deg(); }
  const Eigen::Vector3d& target() const { return task_.target(); }
  const DroneState& drone_state() const { return drone_.state(); }
  const AirPilotTaskState& task_state() const { return task_.state(); }
  const Drone& drone() const { return drone_; }
  const AirPilotTask& task() const { return task_; }
  const control::CascadeOutputs& cascade_outputs() const {
    return drone_.state().cascade.outputs();
  }
  const EnvConfig& config() const { return config_; }
  const QuadrotorModel& quadrotor_model() const { return drone_.quadrotor_model(); }
  const mjModel* mj_model() const { return drone_.mj_model(); }
  mjData* mutable_data() { return drone_.mutable_data(); }  // for tests that inject faults
  int physics_steps_per_agent_step() const { return drone_.physics_steps_per_step(); }

 private:
  EnvConfig config_;  // validated (ValidateRates) before the drone is built from it
  core::EnvSpec spec_;
  Drone drone_;
  AirPilotTask task_;
  StepInfo info_;
  int last_contact_geom_ = -1;  // of the last Step only: not part of the saved state
};

}  // namespace airpilot
