// DisturbanceParams: the [disturbances] TOML section -> Describe()/Validate() -> WindModel,
// SensorModel, MotorNoise and SamplePhysicalScales. Data only; the models hold the operations.
// Units SI; vectors in the world frame ENU (x east, y north, z up).
#pragma once

#include <string>
#include <vector>

#include "common/params.h"
#include "common/rng.h"

namespace airpilot::disturbances {

enum class WindMode { kOff, kConstant, kRandom, kRandomHeading };
enum class GustModel { kOff, kDryden };
// MIL-F-8785C low-altitude intensities; each names a wind speed at 20 ft (see dryden_turbulence.h).
enum class TurbulenceIntensity { kLight, kModerate, kSevere };
enum class NoiseLevel { kOff, kVicon, kOnboard, kCustom };

// Standard deviations of the measurement noise, one value per axis of each quantity.
struct NoiseStds {
  double position = 0.0;  // m, per ENU axis
  double velocity = 0.0;  // m/s, per ENU axis
  double attitude = 0.0;  // rad, per body axis of the small error rotation
  double rate = 0.0;      // rad/s, per body FLU axis

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.position, s.velocity, s.attitude, s.rate);
  }
};

// The presets that noise_level names. Vicon: a motion-capture system (sub-millimetre position,
// as the paper's lab setup reports < 1 mm), velocity and attitude from differentiated markers.
// Onboard: what a PX4 EKF2 fusing optical flow / a rangefinder typically achieves indoors.
inline constexpr NoiseStds kViconNoise{0.0005, 0.005, 0.001, 0.002};
inline constexpr NoiseStds kOnboardNoise{0.05, 0.05, 0.01, 0.01};

struct DisturbanceParams {
  // Mean wind, drawn once per episode.
  std::string wind_mode = "off";           // "off" | "constant" | "random"
  Vec3Param wind_velocity{0.0, 0.0, 0.0};  // m/s, ENU; used when wind_mode = "constant"
  double wind_speed_max = 3.0;  // m/s; "random": speed ~ U[0, max], horizontal, heading ~ U
  // Turbulence on top of the mean wind.
  std::string gusts = "off";                   // "off" | "dryden"
  std::string turbulence_intensity = "light";  // "light" | "moderate" | "severe" | "random"
  double altitude_m = 0.0;  // m above ground for the scale lengths; 0 = the drone's z
  // Measurement noise and delay.
  std::string noise_level = "off";  // "off" | "vicon" | "onboard" | "custom"
  double position_noise_std = 0.0;  // m      ("custom" only)
  double velocity_noise_std = 0.0;  // m/s    ("custom" only)
  double attitude_noise_std = 0.0;  // rad    ("custom" only)
  double rate_noise_std = 0.0;      // rad/s  ("custom" only)
  bool noise_randomize = false;     // per episode: every std scaled by U[0, 1]
  double latency_s = 0.0;
  bool latency_randomize = false;  // per episode: latency uniform in whole steps [0, latency_s] //
                                   // s; must be a whole number of physics steps
  // Actuators and plant.
  double motor_noise_std = 0.0;           // relative thrust noise per rotor per physics step
  double randomize_mass = 0.0;            // relative half-width, per episode (0 = off)
  double randomize_inertia = 0.0;         // relative half-width, per episode (0 = off)
  double randomize_motor_constant = 0.0;  // relative half-width, per episode (0 = off)

  void Describe(ParamList& p);
  // Ranges and choices of every field (walks Describe, so both agree) plus cross-field checks.
  std::vector<ParamError> Validate() const;
  // The checks that need the physics step: latency must be a whole number of steps.
  std::vector<ParamError> ValidateForStep(double physics_dt) const;

  // The choices as enums. An unknown string maps to the "off" value; Validate() reports it.
  WindMode WindModeKind() const;
  GustModel GustKind() const;
  // For "random", the intensity is drawn per episode: this returns light then, and
  // DrawTurbulenceIntensity gives the episode's draw.
  TurbulenceIntensity TurbulenceIntensityKind() const;
  TurbulenceIntensity DrawTurbulenceIntensity(Rng& rng) const;
  NoiseLevel NoiseLevelKind() const;

  // The standard deviations in effect: a preset, the custom fields, or all zero.
  NoiseStds Noise() const;
  // latency_s in physics steps, rounded to the nearest whole step (ValidateForStep checks it).
  int LatencySteps(double physics_dt) const;

  bool WindEnabled() const { return WindModeKind() != WindMode::kOff; }
  bool GustsEnabled() const { return GustKind() != GustModel::kOff; }
  bool AnyNoise() const;
  bool AnyLatency() const { return latency_s > 0.0; }
  bool AnyRandomisation() const {
    return randomize_mass > 0.0 || randomize_inertia > 0.0 || randomize_motor_constant > 0.0;
  }
  bool AnyDisturbance() const {
    return WindEnabled() || GustsEnabled() || AnyNoise() || AnyLatency() || motor_noise_std > 0.0 ||
           AnyRandomisation();
  }
};

}  // namespace airpilot::disturbances
