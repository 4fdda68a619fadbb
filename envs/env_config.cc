#include "envs/env_config.h"

#include <cmath>
#include <sstream>

namespace airpilot {

void ModelParams::Describe(ParamList& p) {
  // The doc is written into every resolved config, which run ids hash: kept as it was (the
  // project root is the installed data folder's layout; docs/configuration.md says the order).
  p.Add("airframe", airframe,
        "the airframe flown: models/airframes/NAME (clover4, or any folder there)");
  p.AddPath("airframe_dir", airframe_dir, airframe_folder,
            "a folder of your own in the airframe format instead of model.airframe ('' for none)");
  p.AddPath("path", path, folder,
            "MJCF scene that includes airframe.xml ('' for the airframe's own scene.xml)");
  p.Add("mass_set", mass_set,
        "file: the MJCF's mass and inertia; else a [mass_sets] name of the airframe.toml");
  p.Add("rotor_drag", rotor_drag, "Gazebo rotor drag, linear in the in-plane airspeed");
  p.Add("body_drag", body_drag, "quadratic body drag with the MJCF's body_drag coefficients");
  p.Add("axial_thrust_loss", axial_thrust_loss,
        "thrust scaled by (1 - v_axial / the airframe's axial_thrust_speed)");
}

void VecEnvParams::Describe(ParamList& p) {
  p.Add("num_envs", num_envs, "", 1, 1 << 20, "number of environments");
  p.Add("threads", threads, "", 1, 1024,
        "worker threads stepping them (results do not depend on it)");
  p.Add("seed", seed, "", 0, 2147483647, "env i is seeded seed + i");
}

std::vector<ParamError> VecEnvParams::Validate() const { return {}; }

std::vector<ParamError> ValidateTimestep(double timestep_s, double agent_rate_hz) {
  std::ostringstream attribute;
  attribute << "<option timestep=\"" << timestep_s << "\">";
  if (!(std::isfinite(timestep_s) && timestep_s > 0.0)) {
    return {{"timestep", attribute.str() + " must be finite and > 0"}};
  }
  const double steps = 1.0 / (timestep_s * agent_rate_hz);
  if (!(steps <= kMaxPhysicsStepsPerAgentStep * (1.0 + 1e-9))) {
    std::ostringstream s;
    s << attribute.str() << " gives " << steps << " physics steps per agent step at "
      << "task.agent_rate_hz = " << agent_rate_hz << " Hz, more than the "
      << kMaxPhysicsStepsPerAgentStep
      << " allowed (at this agent rate the timestep must be at least "
      << 1.0 / (kMaxPhysicsStepsPerAgentStep * agent_rate_hz) << " s)";
    return {{"timestep", s.str(), {"task.agent_rate_hz"}}};
  }
  return {};
}

std::vector<ParamError> ValidateTaskRates(const EnvConfig& config, double physics_rate_hz) {
  std::vector<ParamError> errors;
  const double pos_rate = config.cascade.position_loop_hz;
  const double ratio = pos_rate / config.task.agent_rate_hz;
  if (config.task.agent_rate_hz > pos_rate || std::abs(ratio - std::round(ratio)) > 1e-9) {
    errors.push_back({"agent_rate_hz",
                      "must divide cascade.position_loop_hz (" + std::to_string(pos_rate) + " Hz)",
                      {"cascade.position_loop_hz"}});
  }
  return errors;
}

std::vector<ParamError> ValidateDisturbanceRates(const EnvConfig& config, double physics_rate_hz) {
  std::vector<ParamError> errors;
  for (ParamError& e : config.disturbances.ValidateForStep(1.0 / physics_rate_hz)) {
    errors.push_back(e);
  }
  return errors;
}

std::vector<ParamError> ValidateRates(const EnvConfig& config, double physics_rate_hz) {
  std::vector<ParamError> errors;
  auto add = [&](const std::string& section, std::vector<ParamError> found) {
    for (ParamError& e : found) {
      for (std::string& r : e.related) {
        if (r.find('.') == std::string::npos) r = section + "." + r;
      }
      errors.push_back({section + "." + e.key, e.message, e.related});
    }
  };
  add("model", ValidateTimestep(1.0 / physics_rate_hz, config.task.agent_rate_hz));
  if (!errors.empty()) return errors;
  add("cascade", config.cascade.Validate(physics_rate_hz));
  add("task", ValidateTaskRates(config, physics_rate_hz));
  add("disturbances", ValidateDisturbanceRates(config, physics_rate_hz));
  return errors;
}

}  // namespace airpilot
