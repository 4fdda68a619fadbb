#include "experiments/run/flight.h"

#include <stdexcept>
#include <string>

#include "common/errors.h"

namespace airpilot {

StepResult StepWithController(DroneEnv& env, agents::Controller& controller,
                              std::vector<float>& obs, float* action) {
  agents::ControllerInput input;
  input.observation = obs.data();
  input.observation_size = env.observation_size();
  input.target = env.target();
  input.position = env.drone_state().measurement.position;
  input.velocity = env.drone_state().measurement.velocity;
  input.dt = 1.0 / env.config().task.agent_rate_hz;
  controller.Act(input, action);
  return env.Step(action, obs.data());
}

FlightResult FlyEpisode(DroneEnv& env, agents::Controller& controller, bool stop_at_first_leg,
                        const StepObserver& on_step) {
  if (controller.action_mode() != env.config().task.action_mode) {
    throw BadInputError("controller '" + controller.name() +
                        "' needs task.action_mode = " + controller.action_mode() +
                        ", the env has " + env.config().task.action_mode);
  }
  std::vector<float> obs(env.observation_size());
  float action[DroneEnv::action_size()];
  env.Reset(obs.data());
  FlightResult result;
  for (;;) {
    const StepResult r = StepWithController(env, controller, obs, action);
    if (on_step) on_step(env);
    if (FileStep(env, r, stop_at_first_leg, result)) break;
  }
  return result;
}

bool FileStep(const DroneEnv& env, const StepResult& r, bool stop_at_first_leg,
              FlightResult& flight) {
  ++flight.steps;
  const StepInfo& info = env.info();
  flight.flags |= info.flags;
  if (info.flags & kLegDone) flight.legs.push_back(info.leg);
  flight.episode_return = info.episode_return;
  if (r.terminated || r.truncated || (stop_at_first_leg && !flight.legs.empty())) {
    flight.terminated = r.terminated;
    flight.truncated = r.truncated;
    return true;
  }
  return false;
}

}  // namespace airpilot
