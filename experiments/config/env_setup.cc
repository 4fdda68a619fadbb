#include "experiments/config/env_setup.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <sstream>

#include "experiments/config/airframe_loader.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/data_paths.h"
#include "experiments/config/run_checks.h"

namespace airpilot {
namespace {

template <class Params>
config::Section MakeSection(const std::string& name, Params& params,
                            std::function<std::vector<ParamError>()> validate) {
  config::Section s;
  s.name = name;
  params.Describe(s.params);
  s.validate = std::move(validate);
  return s;
}

}  // namespace

std::string ResolveModelPath(const std::string& path, const std::string& config_folder) {
  const DataPathSearch search = FindDataPath(path, config_folder);
  if (search.found.empty()) throw ModelError(path + ": " + search.NotFound());
  return search.found;
}

std::string ResolveScenePath(const ModelParams& model, const Airframe& airframe) {
  return model.path.empty() ? airframe.ScenePath() : ResolveModelPath(model.path, model.folder);
}

const Airframe& ModelCache::AirframeOf(const ModelParams& model) {
  const std::string folder = FindAirframeFolder(model);
  auto it = airframes_.find(folder);
  if (it == airframes_.end()) it = airframes_.emplace(folder, LoadAirframe(folder)).first;
  return it->second;
}

std::shared_ptr<const QuadrotorModel> ModelCache::Get(const ModelParams& params) {
  const Airframe& airframe = AirframeOf(params);
  const std::pair<std::string, std::string> key{ResolveScenePath(params, airframe),
                                                airframe.folder};
  std::shared_ptr<const QuadrotorModel>& model = models_[key];
  if (!model) {
    try {
      model = std::make_shared<const QuadrotorModel>(key.first, airframe);
    } catch (...) {
      models_.erase(key);
      throw;
    }
  }
  return model;
}

std::vector<config::Section> EnvSections(EnvConfig& c, std::shared_ptr<ModelCache> cache) {
  if (!cache) cache = std::make_shared<ModelCache>();
  // The rate checks need the physics rate, which lives in the model file the config names.
  auto ModelOf = [cache](const EnvConfig& config) { return cache->Get(config.model); };
  std::vector<config::Section> sections;
  // The model's timestep is the model file's: its errors are on model.path and name the file
  // (on model.airframe when the airframe's own scene or files are at fault).
  sections.push_back(
      MakeSection("model", c.model, [&c, cache, ModelOf]() -> std::vector<ParamError> {
        const std::string airframe_key = c.model.airframe_dir.empty() ? "airframe" : "airframe_dir";
        const Airframe* airframe = nullptr;
        try {
          airframe = &cache->AirframeOf(c.model);
        } catch (const ModelError& e) {
          return {{airframe_key, e.what()}};
        }
        std::shared_ptr<const QuadrotorModel> model;
        try {
          model = ModelOf(c);
        } catch (const ModelError& e) {
          if (c.model.path.empty()) return {{airframe_key, e.what()}};
          return {{"path", e.what(), {"model." + airframe_key}}};
        }
        std::vector<ParamError> errors = c.model.Validate();
        if (c.model.mass_set != "file" && !airframe->mass_sets.count(c.model.mass_set)) {
          std::string sets = "file";
          for (const auto& [name, unused] : airframe->mass_sets) sets += ", " + name;
          errors.push_back({"mass_set",
                            "'" + c.model.mass_set + "' is no mass set of " + airframe->toml_path +
                                " (its sets: " + sets + ")",
                            {"model." + airframe_key}});
        }
        for (ParamError& e : ValidateTimestep(model->model()->opt.timestep, c.task.agent_rate_hz)) {
          errors.push_back(
              {"path", model->path() + " (or a file it includes): " + e.message, e.related});
        }
        return errors;
      }));
  // The airframe's PX4 parameters are the cascade's defaults: they fill the [cascade] keys that
  // no input set (models/airframes/README.md).
  sections.back().implied = [&c, cache]() {
    const Airframe& airframe = cache->AirframeOf(c.model);
    std::vector<config::ImpliedSet> sets;
    for (const auto& [key, value] : airframe.px4) {
      sets.push_back({"cascade." + key + "=" + value, airframe.toml_path + " [px4] " + key});
    }
    return sets;
  };
  sections.back().implied_key = "airframe";
  sections.back().implied_related = {"model.airframe_dir"};
  // A model that fails to load, or whose timestep is unusable, is reported once, under
  // model.path; rate checks then wait. Their errors that compare a key with the physics rate name
  // the model file too, and blame model.path as well as the key.
  auto rate_checked = [&c, ModelOf](auto own, auto with_rate) {
    return [&c, own, with_rate, ModelOf]() {
      std::vector<ParamError> errors = own();
      if (!errors.empty()) return errors;
      std::shared_ptr<const QuadrotorModel> model;
      try {
        model = ModelOf(c);
      } catch (const ModelError&) {
        return errors;
      }
      const double timestep = model->model()->opt.timestep;
      if (!ValidateTimestep(timestep, c.task.agent_rate_hz).empty()) return errors;
      for (ParamError& e : with_rate(model->physics_rate_hz())) {
        if (std::find(e.related.begin(), e.related.end(), kPhysicsRateRelated) != e.related.end()) {
          std::ostringstream note;
          note << " (the physics rate is 1 / <option timestep=\"" << timestep << "\"> of "
               << model->path() << ", model.path)";
          e.message += note.str();
          e.related.push_back("model.path");
        }
        errors.push_back(std::move(e));
      }
      return errors;
    };
  };
  sections.push_back(
      MakeSection("cascade", c.cascade,
                  rate_checked([] { return std::vector<ParamError>{}; },
                               [&c](double rate) { return c.cascade.Validate(rate); })));
  sections.push_back(
      MakeSection("task", c.task,
                  rate_checked([&c] { return c.task.Validate(); },
                               [&c](double rate) { return ValidateTaskRates(c, rate); })));
  sections.push_back(MakeSection("reward", c.reward, [&c] { return c.reward.Validate(); }));
  sections.push_back(
      MakeSection("disturbances", c.disturbances,
                  rate_checked([&c] { return c.disturbances.Validate(); },
                               [&c](double rate) { return ValidateDisturbanceRates(c, rate); })));
  sections.push_back(MakeSection("vec_env", c.vec_env, [&c] { return c.vec_env.Validate(); }));
  return sections;
}

std::vector<config::Section> RunSections(RunConfig& c, std::shared_ptr<ModelCache> cache) {
  std::vector<config::Section> sections = EnvSections(c.env, std::move(cache));
  sections.push_back(MakeSection("baselines", c.baselines, [&c] {
    std::vector<ParamError> errors = c.baselines.Validate();
    for (ParamError& e : ValidateBaselineGains(c.baselines, c.env.task, c.run.controller))
      errors.push_back(std::move(e));
    return errors;
  }));
  sections.push_back(MakeSection("baselines.paper_pid", c.baselines.paper_pid,
                                 [] { return std::vector<ParamError>{}; }));
  sections.push_back(MakeSection("ppo", c.ppo, [&c] { return c.ppo.Validate(c.num_envs()); }));
  config::Section train = MakeSection("train", c.train, [&c] {
    std::vector<ParamError> errors = c.train.Validate();
    // train.env stays as it was; a train.task beside it must name the same env.
    const EnvEntry* task = c.envs().Find(c.train.task);
    const EnvEntry* env = c.envs().Find(c.train.env);
    if (task && env && task != env && c.train.env != TrainParams{}.env) {
      errors.push_back({"task",
                        "\"" + c.train.task + "\" is not train.env's env (\"" + c.train.env +
                            "\"): set only train.task",
                        {"env"}});
    }
    return errors;
  });
  train.check = [&c](const Param& p) -> std::optional<std::string> {
    if (p.name != "task" || c.train.task.empty() || c.envs().Find(c.train.task)) {
      return std::nullopt;
    }
    return c.envs().UnknownMessage(c.train.task);
  };
  sections.push_back(std::move(train));
  sections.push_back(MakeSection("pendulum", c.pendulum, [&c] { return c.pendulum.Validate(); }));
  // Sections of registered envs of their own (the built-in ones have none beyond these).
  for (const EnvEntry& e : c.envs().entries()) {
    if (!e.sections) continue;
    for (config::Section& s : e.sections(c)) sections.push_back(std::move(s));
  }
  sections.push_back(MakeSection("run", c.run, [&c] { return c.run.Validate(); }));
  sections.push_back(MakeSection("evaluation", c.evaluation, [&c] {
    std::vector<ParamError> errors = c.evaluation.Validate();
    for (ParamError& e : ValidateEvaluationTarget(c.evaluation, c.env.task))
      errors.push_back(std::move(e));
    return errors;
  }));
  sections.push_back(MakeSection("render", c.render, [&c] {
    return c.render.Validate(std::min(c.evaluation.trajectories, c.evaluation.episodes));
  }));
  return sections;
}

const EnvEntry* RunConfig::FindEnvEntry() const {
  return envs().Find(train.task.empty() ? train.env : train.task);
}

const EnvEntry& RunConfig::env_entry() const {
  const EnvEntry* e = FindEnvEntry();
  if (!e) {
    throw BadInputError("train.task: " +
                        envs().UnknownMessage(train.task.empty() ? train.env : train.task));
  }
  return *e;
}

EnvConfig LoadEnvConfig(const std::string& config_path, const std::vector<std::string>& sets) {
  return ReadRunConfig(config_path, sets).env;
}

RunConfig ReadRunConfig(const std::string& config_path, const std::vector<std::string>& sets) {
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config);
  config::LoadConfig(config_path, sets, sections);
  return config;
}

std::shared_ptr<const QuadrotorModel> LoadModel(const EnvConfig& config,
                                                const std::shared_ptr<ModelCache>& cache) {
  if (cache) return cache->Get(config.model);
  return ModelCache().Get(config.model);
}

}  // namespace airpilot
