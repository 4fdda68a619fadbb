#include "envs/drone_env.h"

#include "common/errors.h"

namespace airpilot {

const EnvConfig& ValidatedRates(const EnvConfig& config, const QuadrotorModel& model) {
  const std::vector<ParamError> errors = ValidateRates(config, model.physics_rate_hz());
  if (!errors.empty()) {
    throw BadInputError(errors.front().key + ": " + errors.front().message);
  }
  return config;
}

template class DroneTaskEnv<AirPilotTask>;

}  // namespace airpilot
