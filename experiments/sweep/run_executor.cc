#include "experiments/sweep/run_executor.h"

#include <chrono>
#include <filesystem>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "envs/render/render_trajectory.h"
#include "experiments/config/controllers.h"
#include "experiments/run/baselines.h"
#include "experiments/run/evaluation.h"
#include "experiments/run/policy_baselines.h"
#include "experiments/run/training.h"
#include "experiments/sweep/run_config.h"
#include "experiments/sweep/stable_id.h"
#include "experiments/sweep/sweep.h"
#include "experiments/sweep/training_store.h"

namespace airpilot {

RunRecord ExecuteRun(const std::string& config_toml, const std::string& source,
                     const RunOptions& options) {
  auto models = std::make_shared<ModelCache>();
  return ExecuteRun(LoadResolvedRunConfig(config_toml, source, models), config_toml, options,
                    models);
}

RunRecord ExecuteRun(RunConfig config, const std::string& config_toml, const RunOptions& options,
                     std::shared_ptr<ModelCache> models) {
  const auto start = std::chrono::steady_clock::now();
  // An experiment run flies the controllers through the drone's legs (its results file is the
  // legs' tables): an env of the registry evaluated otherwise is trained by `airpilot train`.
  const EnvEntry& env = config.env_entry();
  if (env.evaluation != EvaluationKind::kLegs) {
    throw BadInputError("train.task = \"" + env.name +
                        "\": an experiment run (airpilot run, a sweep's runs) flies the drone's "
                        "legs and stores their metrics; this task is evaluated otherwise"
                        ": train it with `airpilot train`");
  }
  // Hashed before the model is loaded: what the id says the run read.
  const RunInputs inputs = ReadRunInputs(config.env.model);
  if (!models) models = std::make_shared<ModelCache>();
  if (options.threads > 0) config.env.vec_env.threads = options.threads;
  const auto progress = [&](const char* phase, int64_t done, int64_t total) {
    if (options.on_progress) options.on_progress({phase, done, total});
  };
  std::shared_ptr<const QuadrotorModel> model = LoadModel(config.env, models);
  ControllerFactory factory;
  std::optional<TrainingCurves> training;
  if (FindController(config.run.controller).needs_policy) {
    TrainOptions train;
    train.out_dir = options.work_dir;
    const std::filesystem::path own = std::filesystem::path(options.work_dir) / "checkpoint.ckpt";
    CheckTrainingInputs(options.work_dir, std::filesystem::exists(own), inputs);
    std::optional<TrainingStore> store;
    if (!options.train_store.empty()) {
      // Another run of this key may be training it: wait, then start from the furthest snapshot
      // within this run's budget (its own checkpoints are snapshots too).
      store.emplace(options.train_store, config_toml, inputs.Text());
      store->Lock();
      const std::string best = store->BestSnapshot(config.train.timesteps, options.on_warning);
      if (!best.empty()) {
        std::filesystem::create_directories(options.work_dir);
        WriteFileAtomically(own.string(), ReadFileBytes(best));  // whole, or not at all
      }
      train.snapshot_dir = store->dir();
    }
    train.resume = std::filesystem::exists(own);
    train.models = models;
    train.on_update = [&](const agents::PpoStats& s) {
      progress("train", s.timesteps, config.train.timesteps);
    };
    progress("train", 0, config.train.timesteps);
    TrainResult trained = RunTraining(config, config_toml, train);
    training = std::move(trained.curves);
    factory = MakePolicyBaseline(config.run.controller, trained.policy, config, model);
  } else {
    if (FindController(config.run.controller).build == ControllerBuild::kTunedPid) {
      progress("tune", 0, 1);
    }
    factory = MakeBaseline(config.run.controller, model, config.env, config.baselines);
  }
  RunRecord record = EvaluateRun(config, config_toml, factory, std::move(training), options,
                                 std::move(model), &inputs);
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

RunRecord EvaluateRun(const RunConfig& config, const std::string& config_toml,
                      const ControllerFactory& factory, std::optional<TrainingCurves> training,
                      const RunOptions& options, std::shared_ptr<const QuadrotorModel> model,
                      const RunInputs* inputs, const BatchPolicyFunction& together) {
  const auto progress = [&](const char* phase, int64_t done, int64_t total) {
    if (options.on_progress) options.on_progress({phase, done, total});
  };
  RunRecord record;
  const RunInputs read = inputs ? RunInputs{} : ReadRunInputs(config.env.model);
  if (!inputs) inputs = &read;
  record.id = RunId(config_toml, *inputs);
  record.inputs = inputs->Text();
  record.status = RunStatus::kComplete;
  record.controller = config.run.controller;
  record.seed = config.run.seed;
  record.config_toml = config_toml;
  record.training = std::move(training);

  const EvaluationParams& e = config.evaluation;
  std::optional<Eigen::Vector3d> target;
  if (e.targets == "fixed") target = Eigen::Vector3d(e.target[0], e.target[1], e.target[2]);
  const int stored = std::min(e.trajectories, e.episodes);
  record.trajectories.resize(stored);
  for (int k = 0; k < stored; ++k) {
    record.trajectories[k].controller = config.run.controller;
    record.trajectory_legs.push_back(k);
  }
  int last_episode = -1;
  const uint64_t seed = static_cast<uint64_t>(e.seed) + config.run.seed;
  if (together) {
    // The episodes' steps interleave: progress at the start and the end only.
    progress("evaluate", 0, e.episodes);
    record.evaluation = EvaluateTogether(
        model, config.env, together, e.episodes, seed, target, [&](int k, const DroneEnv& env) {
          if (k < stored) record.trajectories[k].samples.push_back(SampleOf(env));
        });
  } else {
    record.evaluation = Evaluate(model, config.env, factory, e.episodes, seed, target,
                                 [&](int k, const DroneEnv& env) {
                                   if (k != last_episode) {
                                     progress("evaluate", k, e.episodes);
                                     last_episode = k;
                                   }
                                   if (k < stored)
                                     record.trajectories[k].samples.push_back(SampleOf(env));
                                 });
  }
  progress("evaluate", e.episodes, e.episodes);
  const int videos = std::min<int>(config.render.videos, record.trajectories.size());
  if (videos > 0 && !options.videos_dir.empty()) {
    std::filesystem::create_directories(options.videos_dir);
    for (int k = 0; k < videos; ++k) {
      progress("render", k, videos);
      render::RenderOutputs out;
      out.mp4_path = (std::filesystem::path(options.videos_dir) /
                      (record.id + "_leg" + std::to_string(k) + ".mp4"))
                         .string();
      render::RenderTrajectory(*model, record.trajectories[k], config.render.video, out);
    }
  }
  return record;
}

void WriteRunFile(const std::string& out, const std::string& config_toml, const RunRecord& record) {
  WriteResultsFileAtomically(
      out, SingleRunHeader(StableId(record.id), "run " + record.id, config_toml), {record});
}

}  // namespace airpilot
