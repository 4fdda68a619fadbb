// Env setup: --config FILE + --set overrides -> checked EnvConfig (every section of the schema)
// -> the loaded QuadrotorModel it names. The one path every command takes to an environment.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agents/ppo/ppo_params.h"
#include "envs/env_config.h"
#include "envs/pendulum/pendulum_env.h"
#include "envs/quadrotor_model.h"
#include "envs/track/track_params.h"
#include "experiments/config/baseline_params.h"
#include "experiments/config/env_registry.h"
#include "experiments/config/run_params.h"
#include "experiments/config/run_render_params.h"
#include "experiments/config/section.h"
#include "experiments/config/train_params.h"

namespace airpilot {

// Each airframe read and each model loaded so far, by folder and by (scene, airframe folder):
// rate checks need the model's physics rate and the run needs the model, and a load (textures
// included) costs tens of milliseconds, so one validation, one run or a sweep's many plans share
// one load.
class ModelCache {
 public:
  // The airframe model.airframe or model.airframe_dir names (airframe_loader.h).
  const Airframe& AirframeOf(const ModelParams& model);  // throws ModelError
  // The scene (ResolveScenePath) compiled with that airframe.
  std::shared_ptr<const QuadrotorModel> Get(const ModelParams& model);  // throws ModelError

 private:
  std::map<std::string, Airframe> airframes_;
  std::map<std::pair<std::string, std::string>, std::shared_ptr<const QuadrotorModel>> models_;
};

// Sections of the schema bound to the fields of `config`; `config` must outlive them. Rate checks
// that need the model load the model named by model.path while validating (once per path and
// cache; a fresh cache when none is given).
std::vector<config::Section> EnvSections(EnvConfig& config,
                                         std::shared_ptr<ModelCache> cache = nullptr);

// A model path as the config names it -> the file it names: a relative one from config_folder
// (ModelParams::folder), the working folder, then the data folder (data_paths.h). ModelError
// naming every place tried when none has it.
std::string ResolveModelPath(const std::string& path, const std::string& config_folder);
// The scene a config flies: model.path resolved, or the airframe's own scene when it is "".
std::string ResolveScenePath(const ModelParams& model, const Airframe& airframe);

// Everything a run reads from its config: the env's sections plus the agents'.
struct RunConfig {
  EnvConfig env;
  BaselineParams baselines;
  agents::PpoParams ppo;
  TrainParams train;
  pendulum::PendulumParams pendulum;
  RunParams run;
  EvaluationParams evaluation;
  RunRenderParams render;
  TrackParams track;  // [track]: the track task's (experiments/config/track_env_entry.h)

  // The envs train.task is looked up in; not owned, not part of the TOML (null: BuiltinEnvs()).
  const EnvRegistry* registry = nullptr;

  const EnvRegistry& envs() const { return registry ? *registry : BuiltinEnvs(); }
  // The entry train.task names (train.env's when it is empty); null for an unknown name (the
  // config's validation refuses one, naming the key).
  const EnvEntry* FindEnvEntry() const;
  // FindEnvEntry, or BadInputError naming train.task and the known names.
  const EnvEntry& env_entry() const;
  int num_envs() const {
    const EnvEntry* e = FindEnvEntry();
    return e ? e->vec_env_options(*this).num_envs : env.vec_env.num_envs;
  }
};
std::vector<config::Section> RunSections(RunConfig& config,
                                         std::shared_ptr<ModelCache> cache = nullptr);

// Throws config::ConfigError (bad input, names file:line or --set) or ModelError.
EnvConfig LoadEnvConfig(const std::string& config_path, const std::vector<std::string>& sets);
// The file and the sets as written: nothing derived from [run] (sweep.h's LoadRunConfig is what
// a run flies: seeds spread and the controller's action mode applied).
RunConfig ReadRunConfig(const std::string& config_path, const std::vector<std::string>& sets);
std::shared_ptr<const QuadrotorModel> LoadModel(const EnvConfig& config,
                                                const std::shared_ptr<ModelCache>& cache = nullptr);

}  // namespace airpilot
