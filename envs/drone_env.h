// DroneTaskEnv<T>: action -> T (setpoint) -> Drone (cascade, rotors, MuJoCo physics,
// disturbances) -> T (reward, metrics, flags) -> observation, for any task T (core::Task,
// envs/core/task.h). It composes the two and owns the env's interface (spec, seeding, save /
// restore, checkpoints); the drone is the same whatever the task. DroneEnv is the AirPilot
// point-to-point task's ("goto" in the env registry).
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <iosfwd>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "common/binary_io.h"
#include "common/errors.h"
#include "envs/airpilot_task.h"
#include "envs/control/cascade.h"
#include "envs/core/env.h"
#include "envs/core/task.h"
#include "envs/drone.h"
#include "envs/env_config.h"
#include "envs/quadrotor_model.h"

namespace airpilot {

// Terminated on a crash or out of bounds (no bootstrap); truncated at the time limit or on
// diverged physics (bootstrap from the final observation).
using core::StepResult;

// Everything of an env that changes while it runs, apart from mjData: copied to save and
// restore, which is what makes replay exact.
template <typename TaskState>
struct DroneTaskEnvState {
  DroneState drone;
  TaskState task;
};

template <typename TaskState>
struct TaskEnvSnapshot {
  std::optional<DroneTaskEnvState<TaskState>> state;  // empty until the first Save
  std::vector<mjtNum> mj;                             // time, qpos, qvel, act, qacc_warmstart, ctrl
};
using DroneEnvState = DroneTaskEnvState<AirPilotTaskState>;
using EnvSnapshot = TaskEnvSnapshot<AirPilotTaskState>;

// `config`, once ValidateRates accepts it (the drone's physics sub-steps depend on it); throws
// BadInputError naming the key.
const EnvConfig& ValidatedRates(const EnvConfig& config, const QuadrotorModel& model);

// action -> T -> Drone::Step -> T::Evaluate -> observation, StepResult.
template <typename T>
class DroneTaskEnv {
  static_assert(core::Task<T, Drone, DroneStepResult>, "T must be a core::Task on the Drone");

 public:
  using Task = T;
  using Info = typename T::Info;  // for core::VecEnv
  using Snapshot = TaskEnvSnapshot<typename T::State>;

  // `config` (the drone's sections and the agent rate, task.agent_rate_hz) must have passed
  // validation (the config layer and ValidateRates); the constructor still checks ValidateRates
  // and throws BadInputError naming the key.
  DroneTaskEnv(std::shared_ptr<const QuadrotorModel> model, const EnvConfig& config,
               const typename T::Params& params, uint64_t seed)
      : config_(ValidatedRates(config, *model)),
        drone_(std::move(model), config_.model, config_.cascade, config_.disturbances,
               config_.task.agent_rate_hz),
        task_(params) {
    spec_ =
        core::EnvSpec::Unbounded(task_.observation_size(), T::action_size(), task_.episode_steps());
    task_.SetActionBounds(spec_);
    Seed(seed);
  }
  // A task whose params are read from the EnvConfig itself (AirPilotTask: [task], [reward]).
  DroneTaskEnv(std::shared_ptr<const QuadrotorModel> model, const EnvConfig& config,
               uint64_t seed) requires std::constructible_from<typename T::Params, const EnvConfig&>
      : DroneTaskEnv(std::move(model), config, typename T::Params(config), seed) {}
  DroneTaskEnv(const DroneTaskEnv&) = delete;
  DroneTaskEnv& operator=(const DroneTaskEnv&) = delete;

  // Unbounded actions unless the task bounds them (AirPilotTask: TaskParams::action_squash).
  const core::EnvSpec& spec() const { return spec_; }
  int observation_size() const { return spec_.observation_size; }
  static constexpr int action_size() { return T::action_size(); }

  // Seeds every stream of the env from one seed.
  void Seed(uint64_t seed);
  // Starts an episode (the RNG stream continues) and writes the first observation.
  void Reset(float* observation);
  // One agent step: `action` has action_size() values, `observation` receives the next one.
  StepResult Step(const float* action, float* observation);
  // Step() of n envs (at most kStepsTogether) at once, their drones in lockstep
  // (Drone::StepTogether): the same numbers as n calls of Step(), in less time.
  static constexpr int kStepsTogether = Drone::kMaxTogether;
  static void StepTogether(DroneTaskEnv* const* envs, const float* const* actions,
                           float* const* observations, StepResult* results, int n);
  const Info& info() const { return info_; }
  // Starts a new leg toward `target` from where the drone is now, without a reset (missions
  // steer through waypoints this way), and rewrites `observation` for it (AirPilotTask).
  void SetTarget(const Eigen::Vector3d& target, float* observation) {
    task_.SetTarget(target, drone_, observation);
  }
  // Rewrites `observation` from the current state.
  void WriteObservation(float* observation) const { task_.WriteObservation(drone_, observation); }
  // A geom of the world that the drone touched during the last Step (the first seen), or -1.
  int last_contact_geom() const { return last_contact_geom_; }

  void Save(Snapshot& snapshot) const;
  void Restore(const Snapshot& snapshot);
  // The same state through a binary stream, for checkpoints: the drone's part and the task's,
  // each by its own field list (the task's by T::WriteState). ReadState throws
  // std::runtime_error on a truncated stream or one written by another build or model, and
  // then leaves the env as it was.
  void WriteState(std::ostream& out) const;
  void ReadState(std::istream& in);

  // True state, for metrics, trajectories and tests (ENU / FLU, SI).
  Eigen::Vector3d position() const { return drone_.position(); }
  Eigen::Vector3d velocity() const { return drone_.velocity(); }
  Eigen::Quaterniond attitude() const { return drone_.attitude(); }  // body FLU -> world ENU
  double time() const { return drone_.time(); }
  double tilt_deg() const { return drone_.tilt_deg(); }
  const Eigen::Vector3d& target() const { return task_.target(); }  // AirPilotTask
  const DroneState& drone_state() const { return drone_.state(); }
  const typename T::State& task_state() const { return task_.state(); }
  const Drone& drone() const { return drone_; }
  const T& task() const { return task_; }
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
  T task_;
  Info info_;
  int last_contact_geom_ = -1;  // of the last Step only: not part of the saved state
};

template <typename T>
void DroneTaskEnv<T>::Seed(uint64_t seed) {
  task_.Seed(seed);
  drone_.Seed(seed);
}

template <typename T>
void DroneTaskEnv<T>::Reset(float* observation) {
  task_.Reset(drone_, observation);
  info_ = Info{};
}

template <typename T>
StepResult DroneTaskEnv<T>::Step(const float* action, float* observation) {
  DroneTaskEnv* self = this;
  StepResult result;
  StepTogether(&self, &action, &observation, &result, 1);
  return result;
}

template <typename T>
void DroneTaskEnv<T>::StepTogether(DroneTaskEnv* const* envs, const float* const* actions,
                                   float* const* observations, StepResult* results, int n) {
  if (n < 1 || n > kStepsTogether) {
    throw std::logic_error("DroneTaskEnv::StepTogether: 1 to kStepsTogether envs");
  }
  // The stages of one agent step, as mj_step = mj_step1 + mj_step2: the task turns the action
  // into the drone's setpoint, the drone flies the physics steps, the task judges the result
  // and writes the agent's next observation.
  typename T::Before before[kStepsTogether];
  Drone* drones[kStepsTogether];
  DroneStepResult physics[kStepsTogether];
  for (int i = 0; i < n; ++i) {
    DroneTaskEnv& env = *envs[i];
    env.task_.ApplyAction(actions[i], env.drone_, env.info_);
    before[i] = env.task_.BeforeStep(env.drone_);
    drones[i] = &env.drone_;
  }
  Drone::StepTogether(drones, physics, n);
  for (int i = 0; i < n; ++i) {
    DroneTaskEnv& env = *envs[i];
    env.last_contact_geom_ = physics[i].contact_geom;
    results[i] = env.task_.Evaluate(env.drone_, physics[i], before[i], env.info_);
    env.task_.WriteObservation(env.drone_, observations[i]);
  }
}

template <typename T>
void DroneTaskEnv<T>::Save(Snapshot& snapshot) const {
  if (snapshot.state) {
    snapshot.state->drone = drone_.state();
    snapshot.state->task = task_.state();
  } else {
    snapshot.state.emplace(DroneTaskEnvState<typename T::State>{drone_.state(), task_.state()});
  }
  drone_.SaveData(snapshot.mj);
}

template <typename T>
void DroneTaskEnv<T>::Restore(const Snapshot& snapshot) {
  if (!snapshot.state) throw std::logic_error("DroneTaskEnv::Restore: empty snapshot");
  task_.set_state(snapshot.state->task);
  drone_.Restore(snapshot.state->drone, snapshot.mj);
}

// The mjData part is the snapshot's; the drone's and the task's state are written by their own
// field lists (BinaryWriter::Field: no padding byte, and another build's list is refused by its
// byte count).
template <typename T>
void DroneTaskEnv<T>::WriteState(std::ostream& stream) const {
  Snapshot snapshot;
  Save(snapshot);
  BinaryWriter out(stream);
  out.Tag("CENV");
  out.Tag("DRON");
  out.Field(snapshot.state->drone);
  out.Tag("TASK");
  task_.WriteState(out);
  out.DoubleVector(snapshot.mj);
  out.Field(info_);
}

template <typename T>
void DroneTaskEnv<T>::ReadState(std::istream& stream) {
  Snapshot snapshot;
  Save(snapshot);  // sized buffers and a state to overwrite
  const typename T::State task_before = task_.state();
  Info info = info_;
  try {
    BinaryReader in(stream);
    in.Tag("CENV");
    in.Tag("DRON");
    in.Field(snapshot.state->drone, "env drone state");
    in.Tag("TASK");
    task_.ReadState(in);
    snapshot.state->task = task_.state();
    const size_t mj_size = snapshot.mj.size();
    in.DoubleVector(snapshot.mj, mj_size, "env mjData");
    if (snapshot.mj.size() != mj_size) {
      throw std::runtime_error("checkpoint does not match: the env's model has another size");
    }
    in.Field(info, "env info");
  } catch (...) {
    task_.set_state(task_before);
    throw;
  }
  info_ = info;
  Restore(snapshot);
}

// The AirPilot point-to-point task's env, compiled once (envs/drone_env.cc).
extern template class DroneTaskEnv<AirPilotTask>;
using DroneEnv = DroneTaskEnv<AirPilotTask>;

}  // namespace airpilot
