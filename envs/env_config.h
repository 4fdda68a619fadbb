// EnvConfig: one params struct per component of a DroneEnv / VecEnv (model, cascade, task,
// reward, disturbances, vec env), each described into the config schema under its own table.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/params.h"
#include "envs/control/cascade_params.h"
#include "envs/disturbances/disturbance_params.h"
#include "envs/reward.h"
#include "envs/task_params.h"

namespace airpilot {

struct ModelParams {
  // The airframe flown (models/airframes/README.md): a folder models/airframes/NAME found through
  // the data paths, or airframe_dir (a folder of the same format) when it is not empty.
  std::string airframe = "clover4";
  std::string airframe_dir;
  std::string airframe_folder;  // no key: set by the config loader (airframe_dir's)
  // The scene; "" for the airframe's own. Relative paths: from `folder` (the config file's that
  // set it), the working folder, then the installed data folder (experiments/config/data_paths.h).
  std::string path;
  std::string folder;             // no key: set by the config loader
  std::string mass_set = "file";  // file: the MJCF's; else a [mass_sets] name of the airframe
  bool rotor_drag = true;         // Gazebo rotor drag (induced drag, linear in airspeed)
  bool body_drag = true;          // quadratic body drag
  bool axial_thrust_loss = true;  // thrust scaled by (1 - v_axial / 25) as the Gazebo rotor

  void Describe(ParamList& p);
  std::vector<ParamError> Validate() const { return {}; }
};

struct VecEnvParams {
  int num_envs = 1;
  int threads = 1;
  int seed = 0;  // env i is seeded seed + i

  void Describe(ParamList& p);
  std::vector<ParamError> Validate() const;
};

struct EnvConfig {
  ModelParams model;
  control::CascadeParams cascade;
  TaskParams task;
  RewardParams reward;
  disturbances::DisturbanceParams disturbances;
  VecEnvParams vec_env;
};

// The most physics steps one agent step may take. The default model (timestep 0.002 s, 500 Hz)
// takes 20 at the default agent rate (25 Hz) and 500 at the slowest (1 Hz); a timestep of 1e-5 s
// would take 4000 (2.2 s of compute per episode) and one of 1e-12 s never ends a step.
inline constexpr double kMaxPhysicsStepsPerAgentStep = 1000.0;

// The model's timestep (s, <option timestep> of its MJCF) against the agent rate: an error with
// key "timestep" when it is not finite and > 0, or when an agent step would take more than
// kMaxPhysicsStepsPerAgentStep physics steps (related: task.agent_rate_hz); none when usable.
std::vector<ParamError> ValidateTimestep(double timestep_s, double agent_rate_hz);

// Checks that need the model's physics rate, one function per section so that each error names
// its own key: loop rates dividing the physics rate, the agent rate dividing the position-loop
// rate, latency in whole physics steps. Keys are relative to the section.
std::vector<ParamError> ValidateTaskRates(const EnvConfig& config, double physics_rate_hz);
std::vector<ParamError> ValidateDisturbanceRates(const EnvConfig& config, double physics_rate_hz);
// All of them with section-prefixed keys ("cascade.rate_loop_hz"), after ValidateTimestep
// ("model.timestep"; the others wait for a usable timestep).
std::vector<ParamError> ValidateRates(const EnvConfig& config, double physics_rate_hz);

}  // namespace airpilot
