#include "envs/disturbances/disturbance_params.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace airpilot::disturbances {
namespace {

// A latency this close to a whole number of steps counts as whole: "0.004" with dt = 0.002 is
// 1.9999999999999998 steps in binary, and nobody means a 1e-9-step latency.
constexpr double kStepTolerance = 1e-6;

}  // namespace

void DisturbanceParams::Describe(ParamList& p) {
  p.AddChoice("wind_mode", wind_mode, {"off", "constant", "random", "random_heading"},
              "mean wind: off, constant (wind_velocity), random per episode (speed ~ U[0, "
              "wind_speed_max], horizontal, heading ~ U[0, 2 pi)) or random_heading (speed "
              "wind_speed_max, heading ~ U[0, 2 pi))");
  p.Add("wind_velocity", wind_velocity, "m/s", -30.0, 30.0,
        "mean wind in the world frame ENU (air moving towards +x = east) for wind_mode constant");
  p.Add("wind_speed_max", wind_speed_max, "m/s", 0.0, 30.0,
        "upper bound of the per-episode mean wind speed for wind_mode random");
  p.AddChoice("gusts", gusts, {"off", "dryden"},
              "turbulence on top of the mean wind: off or the MIL-F-8785C Dryden model");
  p.AddChoice("turbulence_intensity", turbulence_intensity,
              {"light", "moderate", "severe", "random"},
              "MIL-F-8785C low-altitude intensity: wind at 20 ft of 15, 30 or 45 kt, "
              "sigma_w = 0.1 W20; random: one of the three per episode");
  p.Add("altitude_m", altitude_m, "m", 0.0, 304.8,
        "altitude above ground for the Dryden scale lengths and intensities; 0 = the drone's "
        "altitude each step (clamped to [10 ft, 1000 ft], the low-altitude model's range)");
  p.AddChoice("noise_level", noise_level, {"off", "vicon", "onboard", "custom"},
              "measurement noise: off, vicon (0.5 mm, 5 mm/s, 1 mrad, 2 mrad/s), onboard "
              "EKF-like (5 cm, 5 cm/s, 10 mrad, 10 mrad/s) or custom (the *_noise_std fields)");
  p.Add("position_noise_std", position_noise_std, "m", 0.0, 10.0,
        "custom noise: position standard deviation per ENU axis");
  p.Add("velocity_noise_std", velocity_noise_std, "m/s", 0.0, 10.0,
        "custom noise: velocity standard deviation per ENU axis");
  p.Add("attitude_noise_std", attitude_noise_std, "rad", 0.0, 1.0,
        "custom noise: standard deviation per body axis of a small random error rotation");
  p.Add("rate_noise_std", rate_noise_std, "rad/s", 0.0, 10.0,
        "custom noise: body-rate standard deviation per body FLU axis");
  p.Add("noise_randomize", noise_randomize,
        "per episode, scale every noise standard deviation by U[0, 1]");
  p.Add("latency_s", latency_s, "s", 0.0, 1.0,
        "measurement latency; must be a whole number of physics steps");
  p.Add("latency_randomize", latency_randomize,
        "per episode, draw the latency uniformly in whole physics steps from [0, latency_s]");
  p.Add("motor_noise_std", motor_noise_std, "", 0.0, 0.5,
        "relative thrust noise, independent per rotor and physics step: T (1 + std N(0, 1))");
  p.Add("randomize_mass", randomize_mass, "", 0.0, 0.9,
        "relative half-width of the per-episode mass factor U[1 - w, 1 + w] (0 = off)");
  p.Add("randomize_inertia", randomize_inertia, "", 0.0, 0.9,
        "relative half-width of the per-episode inertia factor, one factor for all axes (0 = off)");
  p.Add("randomize_motor_constant", randomize_motor_constant, "", 0.0, 0.9,
        "relative half-width of the per-episode thrust-coefficient factor, one for all rotors "
        "(0 = off)");
}

std::vector<ParamError> DisturbanceParams::Validate() const {
  std::vector<ParamError> errors;
  // Ranges and choices from the one list Describe() writes.
  errors = RangeErrorsOf(*this);
  return errors;
}

std::vector<ParamError> DisturbanceParams::ValidateForStep(double physics_dt) const {
  std::vector<ParamError> errors;
  if (!(physics_dt > 0.0)) {
    errors.push_back({"latency_s", "the physics step must be positive"});
    return errors;
  }
  const double steps = latency_s / physics_dt;
  if (!(std::abs(steps - std::round(steps)) <= kStepTolerance)) {
    std::ostringstream s;
    s << "latency " << latency_s << " s is not a whole number of physics steps of " << physics_dt
      << " s";
    errors.push_back({"latency_s", s.str(), {kPhysicsRateRelated}});
  }
  return errors;
}

WindMode DisturbanceParams::WindModeKind() const {
  if (wind_mode == "constant") return WindMode::kConstant;
  if (wind_mode == "random") return WindMode::kRandom;
  if (wind_mode == "random_heading") return WindMode::kRandomHeading;
  return WindMode::kOff;
}

GustModel DisturbanceParams::GustKind() const {
  return gusts == "dryden" ? GustModel::kDryden : GustModel::kOff;
}

TurbulenceIntensity DisturbanceParams::DrawTurbulenceIntensity(Rng& rng) const {
  if (turbulence_intensity != "random") return TurbulenceIntensityKind();
  const int k = static_cast<int>(rng.Uniform() * 3.0);
  return k == 0 ? TurbulenceIntensity::kLight
                : (k == 1 ? TurbulenceIntensity::kModerate : TurbulenceIntensity::kSevere);
}

TurbulenceIntensity DisturbanceParams::TurbulenceIntensityKind() const {
  if (turbulence_intensity == "moderate") return TurbulenceIntensity::kModerate;
  if (turbulence_intensity == "severe") return TurbulenceIntensity::kSevere;
  return TurbulenceIntensity::kLight;
}

NoiseLevel DisturbanceParams::NoiseLevelKind() const {
  if (noise_level == "vicon") return NoiseLevel::kVicon;
  if (noise_level == "onboard") return NoiseLevel::kOnboard;
  if (noise_level == "custom") return NoiseLevel::kCustom;
  return NoiseLevel::kOff;
}

NoiseStds DisturbanceParams::Noise() const {
  switch (NoiseLevelKind()) {
    case NoiseLevel::kVicon:
      return kViconNoise;
    case NoiseLevel::kOnboard:
      return kOnboardNoise;
    case NoiseLevel::kCustom:
      return {position_noise_std, velocity_noise_std, attitude_noise_std, rate_noise_std};
    case NoiseLevel::kOff:
      break;
  }
  return {};
}

bool DisturbanceParams::AnyNoise() const {
  const NoiseStds n = Noise();
  return n.position > 0.0 || n.velocity > 0.0 || n.attitude > 0.0 || n.rate > 0.0;
}

int DisturbanceParams::LatencySteps(double physics_dt) const {
  if (!(physics_dt > 0.0) || !(latency_s > 0.0)) return 0;
  return static_cast<int>(std::lround(latency_s / physics_dt));
}

}  // namespace airpilot::disturbances
