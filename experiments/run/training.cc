#include "experiments/run/training.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <istream>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/errors.h"
#include "experiments/config/toml_writer.h"
#include "experiments/run/checkpoint.h"
#include "experiments/run/curves_recorder.h"
#include "experiments/run/env_memory.h"
#include "experiments/run/policy_baselines.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

// What a resumed run must share with its checkpoint: the config without [train] (a resumed run
// may change the budget and intervals) and without what only uses the policy ([run]'s controller,
// [evaluation], [render]), so that a sweep's runs may resume from one another's snapshots.
std::string TrainedPart(const std::string& toml) {
  return config::WithoutTables(toml, {"train", "run", "evaluation", "render"});
}

// EvaluationKind::kEpisodeReturns: eval_episodes episodes of one env of the entry seeded
// eval_seed, the mean return (any env of the registry).
double MeanEpisodeReturn(const BatchPolicyFunction& policy, const EnvEntry& entry,
                         const RunConfig& config, std::shared_ptr<const QuadrotorModel> model) {
  std::unique_ptr<core::VectorEnv> env = entry.make_vec_env(
      config, std::move(model), {1, 1, static_cast<uint64_t>(config.train.eval_seed)});
  env->Reset();
  double total = 0.0;
  core::BatchMatrix actions(1, env->action_size());
  for (int episode = 0; episode < config.train.eval_episodes;) {
    policy(env->observations().data(), 1, actions.data());
    core::ClipToActionBounds(env->spec(), actions);
    env->Step(actions);
    total += env->rewards()[0];
    if (env->terminated()[0] || env->truncated()[0]) ++episode;
  }
  return total / config.train.eval_episodes;
}

}  // namespace

std::string SnapshotFile(const std::string& dir, int64_t timesteps) {
  return (fs::path(dir) / (std::to_string(timesteps) + ".ckpt")).string();
}

EvaluationResult EvaluatePolicy(const PolicyFunction& policy, const RunConfig& config,
                                std::shared_ptr<const QuadrotorModel> model) {
  // Row by row: each episode's numbers as flown alone (a batched forward of our network may
  // round differently; docs/performance.md, issue 28).
  const core::EnvSpec spec = config.env_entry().spec(config);
  return EvaluatePolicy(RowByRow(policy, spec.observation_size, spec.action_size), config,
                        std::move(model));
}

EvaluationResult EvaluatePolicy(const BatchPolicyFunction& policy, const RunConfig& config,
                                std::shared_ptr<const QuadrotorModel> model) {
  const EnvEntry& entry = config.env_entry();
  if (entry.evaluate) return entry.evaluate(policy, config, std::move(model));
  switch (entry.evaluation) {
    case EvaluationKind::kLegs:
      return EvaluateTogether(std::move(model), config.env, policy, config.train.eval_episodes,
                              static_cast<uint64_t>(config.train.eval_seed));
    case EvaluationKind::kEpisodeReturns:
      break;
  }
  EvaluationResult r;
  r.summary.mean_return = MeanEpisodeReturn(policy, entry, config, std::move(model));
  return r;
}

LoadedPolicy LoadPolicy(const std::string& path) {
  LoadedPolicy loaded;
  loaded.config_toml = ReadCheckpointFile(
      path,
      [&](std::istream& in) {
        loaded.policy =
            std::make_shared<agents::PpoTrainer>(agents::PpoTrainer::FromCheckpoint(in));
      },
      /*whole_file=*/false);  // the env state and curves follow; a policy needs neither
  return loaded;
}

namespace {

void CheckLearner(const RunConfig& config) {
  if (config.train.learner != "ppo") {
    throw BadInputError("train.learner = \"" + config.train.learner +
                        "\" trains in Python: `airpilot run` hands such a run to "
                        "python3 -m airpilot.sb3_run; this trains our PPO only");
  }
}

// The output folder's checkpoint files, once the folder exists and holds a checkpoint exactly
// when the run resumes.
struct OutputFiles {
  std::string checkpoint;        // OUT/checkpoint.ckpt: the latest, what --resume reads
  std::string final_checkpoint;  // OUT/final.ckpt
};

OutputFiles PrepareOutput(const TrainOptions& options) {
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec || !fs::is_directory(options.out_dir)) {
    throw BadInputError(options.out_dir + ": cannot create the output folder (" +
                        (ec ? ec.message() : "a file of that name exists") + ")");
  }
  OutputFiles files;
  files.checkpoint = (fs::path(options.out_dir) / "checkpoint.ckpt").string();
  files.final_checkpoint = (fs::path(options.out_dir) / "final.ckpt").string();
  if (!options.resume && fs::exists(files.checkpoint)) {
    throw BadInputError(files.checkpoint +
                        " exists: pass --resume to continue that run, or "
                        "choose another --out (nothing was overwritten)");
  }
  if (options.resume && !fs::exists(files.checkpoint)) {
    throw BadInputError(files.checkpoint + ": no checkpoint to resume from");
  }
  return files;
}

// The env a training steps and checkpoints: the registry entry's VectorEnv, with the recorder
// that files the drone's episodes and legs into the curves where its infos are the drone's
// (whose running sums follow the env's state in a checkpoint).
struct TrainingEnv {
  std::unique_ptr<core::VectorEnv> vec;
  std::unique_ptr<CurvesRecorder> recorder;  // the drone's only; destroyed before vec

  void WriteState(std::ostream& out) const {
    vec->WriteState(out);
    if (recorder) recorder->WriteState(out);
  }
  void ReadState(std::istream& in) {
    vec->ReadState(in);
    if (recorder) recorder->ReadState(in);
  }
};

// `model`: the drone's (null for an env without it); the recorder files into `curves`.
TrainingEnv MakeTrainingEnv(const RunConfig& config,
                            const std::shared_ptr<const QuadrotorModel>& model,
                            TrainingCurves* curves) {
  const EnvEntry& entry = config.env_entry();
  TrainingEnv env;
  const core::VecEnvOptions options = entry.vec_env_options(config);
  if (entry.drone) CheckVecEnvMemory(*model, config.env, options.num_envs);
  env.vec = entry.make_vec_env(config, model, options);
  if (auto* drone = dynamic_cast<DroneVecEnv*>(env.vec.get())) {
    env.recorder = std::make_unique<CurvesRecorder>(*drone, curves);
  }
  return env;
}

// The trainer, the env and the curves as `checkpoint` holds them; throws BadInputError if it
// was written with another configuration outside [train].
std::shared_ptr<agents::PpoTrainer> Resume(const std::string& checkpoint,
                                           const std::string& config_toml, TrainingEnv& env,
                                           TrainingCurves& curves) {
  std::shared_ptr<agents::PpoTrainer> trainer;
  const std::string stored = ReadCheckpointFile(checkpoint, [&](std::istream& in) {
    trainer = std::make_shared<agents::PpoTrainer>(agents::PpoTrainer::FromCheckpoint(in));
    env.ReadState(in);
    BinaryReader reader(in);
    curves.Read(reader);
  });
  if (TrainedPart(stored) != TrainedPart(config_toml)) {
    throw BadInputError(checkpoint +
                        " was written with another configuration (outside "
                        "[train]); resume with the run's own config");
  }
  return trainer;
}

// Writes checkpoint files (the config, the trainer, the env, the curves), each only while the
// policy is finite: a diverged update (NaN or infinite weights) ends the training with an error
// before it is written anywhere, so the last checkpoint stays the last good one.
class CheckpointWriter {
 public:
  // `last_saved`: the timesteps of the checkpoint already on disk (a resume's), -1 for none.
  // The config, trainer, env and curves are not copied: they must outlive the writer.
  CheckpointWriter(const std::string& config_toml, const std::string& checkpoint,
                   const agents::PpoTrainer& trainer, const TrainingEnv& env,
                   const TrainingCurves& curves, int64_t last_saved)
      : config_toml_(config_toml),
        checkpoint_(checkpoint),
        trainer_(trainer),
        env_(env),
        curves_(curves),
        last_saved_(last_saved) {}

  // Throws std::runtime_error naming the diverged part and the last good checkpoint.
  void CheckFinite() const {
    const std::string bad = agents::NonFinitePart(trainer_.state());
    if (bad.empty()) return;
    throw std::runtime_error(fmt::format(
        "training diverged at {} timesteps: the policy's {} are no longer finite (NaN or "
        "infinity); nothing of it was written{}",
        trainer_.timesteps(), bad,
        last_saved_ >= 0 ? fmt::format("; the last good checkpoint, {} at {} timesteps, is kept",
                                       checkpoint_, last_saved_)
                         : ""));
  }

  void Save(const std::string& path) {
    CheckFinite();
    last_saved_ = trainer_.timesteps();
    WriteCheckpointFile(path, config_toml_, [&](std::ostream& out) {
      trainer_.Save(out);
      env_.WriteState(out);
      BinaryWriter writer(out);
      curves_.Write(writer);
    });
  }

 private:
  const std::string& config_toml_;
  std::string checkpoint_;  // named in the divergence error
  const agents::PpoTrainer& trainer_;
  const TrainingEnv& env_;
  const TrainingCurves& curves_;
  int64_t last_saved_;
};

}  // namespace

TrainResult RunTraining(const RunConfig& config, const std::string& config_toml,
                        const TrainOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckLearner(config);
  const OutputFiles files = PrepareOutput(options);
  TrainResult result;
  std::shared_ptr<const QuadrotorModel> model =
      config.env_entry().drone ? LoadModel(config.env, options.models) : nullptr;
  TrainingEnv env = MakeTrainingEnv(config, model, &result.curves);
  std::shared_ptr<agents::PpoTrainer> trainer =
      options.resume ? Resume(files.checkpoint, config_toml, env, result.curves)
                     : std::make_shared<agents::PpoTrainer>(env.vec->observation_size(),
                                                            env.vec->action_size(),
                                                            env.vec->num_envs(), config.ppo);
  CheckpointWriter writer(config_toml, files.checkpoint, *trainer, env, result.curves,
                          options.resume ? trainer->timesteps() : -1);

  const int64_t eval_every = config.train.eval_interval;
  const int64_t ckpt_every = config.train.checkpoint_interval;
  int64_t last = trainer->timesteps();
  trainer->Learn(*env.vec, config.train.timesteps, [&](const agents::PpoStats& stats) {
    writer.CheckFinite();
    result.curves.updates.push_back(stats);
    const int64_t now = stats.timesteps;
    if (eval_every > 0 && now / eval_every != last / eval_every) {
      result.curves.evaluations.push_back(
          {now, EvaluatePolicy(PolicyOf(trainer), config, model).summary});
    }
    if (ckpt_every > 0 && now / ckpt_every != last / ckpt_every) {
      writer.Save(files.checkpoint);
      if (!options.snapshot_dir.empty()) writer.Save(SnapshotFile(options.snapshot_dir, now));
    }
    last = now;
    if (options.on_update) options.on_update(stats);
    return true;
  });
  writer.Save(files.checkpoint);
  writer.Save(files.final_checkpoint);
  if (!options.snapshot_dir.empty()) {
    writer.Save(SnapshotFile(options.snapshot_dir, trainer->timesteps()));
  }
  result.final_evaluation = EvaluatePolicy(PolicyOf(trainer), config, model).summary;
  result.timesteps = trainer->timesteps();
  result.final_checkpoint = files.final_checkpoint;
  result.policy = trainer;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace airpilot
