#include "envs/drone_env.h"

#include <stdexcept>

#include "common/errors.h"

namespace airpilot {
namespace {

// The config, once ValidateRates accepts it: the drone's physics sub-steps depend on it.
const EnvConfig& Validated(const EnvConfig& config, const QuadrotorModel& model) {
  const std::vector<ParamError> errors = ValidateRates(config, model.physics_rate_hz());
  if (!errors.empty()) {
    throw BadInputError(errors.front().key + ": " + errors.front().message);
  }
  return config;
}

}  // namespace

DroneEnv::DroneEnv(std::shared_ptr<const QuadrotorModel> model, const EnvConfig& config,
                   uint64_t seed)
    : config_(Validated(config, *model)),
      spec_(core::EnvSpec::Unbounded(config.task.ObservationSize(), TaskParams::kActionSize,
                                     config.task.episode_steps)),
      drone_(std::move(model), config_.model, config_.cascade, config_.disturbances,
             config_.task.agent_rate_hz),
      task_(config_.task, config_.reward) {
  SetActionBounds(config_.task, spec_);
  Seed(seed);
}

void DroneEnv::Seed(uint64_t seed) {
  task_.Seed(seed);
  drone_.Seed(seed);
}

void DroneEnv::Reset(float* observation) {
  task_.Reset(drone_, observation);
  info_ = StepInfo{};
}

void DroneEnv::SetTarget(const Eigen::Vector3d& target, float* observation) {
  task_.SetTarget(target, drone_, observation);
}

StepResult DroneEnv::Step(const float* action, float* observation) {
  DroneEnv* self = this;
  StepResult result;
  StepTogether(&self, &action, &observation, &result, 1);
  return result;
}

void DroneEnv::StepTogether(DroneEnv* const* envs, const float* const* actions,
                            float* const* observations, StepResult* results, int n) {
  if (n < 1 || n > kStepsTogether) {
    throw std::logic_error("DroneEnv::StepTogether: 1 to kStepsTogether envs");
  }
  // The stages of one agent step, as mj_step = mj_step1 + mj_step2: the task turns the action
  // into the drone's setpoint, the drone flies the physics steps, the task judges the result
  // and writes the agent's next observation.
  double distance_before[kStepsTogether];
  Drone* drones[kStepsTogether];
  DroneStepResult physics[kStepsTogether];
  for (int i = 0; i < n; ++i) {
    DroneEnv& env = *envs[i];
    env.info_.flags = 0;
    env.task_.ApplyAction(actions[i], env.drone_, env.info_.flags);
    distance_before[i] = env.task_.distance_to_target();
    drones[i] = &env.drone_;
  }
  Drone::StepTogether(drones, physics, n);
  for (int i = 0; i < n; ++i) {
    DroneEnv& env = *envs[i];
    env.last_contact_geom_ = physics[i].contact_geom;
    results[i] = env.task_.Evaluate(env.drone_, physics[i], distance_before[i], env.info_);
    env.task_.WriteObservation(env.drone_.measurement(), observations[i]);
  }
}

void DroneEnv::Save(EnvSnapshot& snapshot) const {
  if (snapshot.state) {
    snapshot.state->drone = drone_.state();
    snapshot.state->task = task_.state();
  } else {
    snapshot.state.emplace(DroneEnvState{drone_.state(), task_.state()});
  }
  drone_.SaveData(snapshot.mj);
}

void DroneEnv::Restore(const EnvSnapshot& snapshot) {
  if (!snapshot.state) throw std::logic_error("DroneEnv::Restore: empty snapshot");
  task_.set_state(snapshot.state->task);
  drone_.Restore(snapshot.state->drone, snapshot.mj);
}

}  // namespace airpilot
