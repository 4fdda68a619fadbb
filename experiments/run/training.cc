#include "experiments/run/training.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <stdexcept>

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

double PendulumMeanReturn(const PolicyFunction& policy, const RunConfig& config) {
  pendulum::PendulumParams p = config.pendulum;
  p.num_envs = 1;
  p.seed = config.train.eval_seed;
  pendulum::PendulumVecEnv env(p);
  env.Reset();
  double total = 0.0;
  core::BatchMatrix actions(1, env.action_size());
  for (int episode = 0; episode < config.train.eval_episodes;) {
    policy(env.observations().data(), actions.data());
    core::ClipToActionBounds(env.spec(), actions);
    env.Step(actions);
    total += env.rewards()[0];
    if (env.terminated()[0] || env.truncated()[0]) ++episode;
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
  const bool swing = config.train.env == "pendulum";
  return EvaluatePolicy(
      RowByRow(policy, swing ? pendulum::kObservationSize : config.env.task.ObservationSize(),
               swing ? pendulum::kActionSize : TaskParams::kActionSize),
      config, std::move(model));
}

EvaluationResult EvaluatePolicy(const BatchPolicyFunction& policy, const RunConfig& config,
                                std::shared_ptr<const QuadrotorModel> model) {
  if (config.train.env == "pendulum") {
    EvaluationResult r;
    r.summary.mean_return = PendulumMeanReturn(
        [&policy](const float* observation, float* action) { policy(observation, 1, action); },
        config);
    return r;
  }
  return EvaluateTogether(std::move(model), config.env, policy, config.train.eval_episodes,
                          static_cast<uint64_t>(config.train.eval_seed));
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

TrainResult RunTraining(const RunConfig& config, const std::string& config_toml,
                        const TrainOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (config.train.learner != "ppo") {
    throw BadInputError("train.learner = \"" + config.train.learner +
                        "\" trains in Python: `airpilot run` hands such a run to "
                        "python3 -m airpilot.sb3_run; this trains our PPO only");
  }
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec || !fs::is_directory(options.out_dir)) {
    throw BadInputError(options.out_dir + ": cannot create the output folder (" +
                        (ec ? ec.message() : "a file of that name exists") + ")");
  }
  const std::string checkpoint = (fs::path(options.out_dir) / "checkpoint.ckpt").string();
  const std::string final_path = (fs::path(options.out_dir) / "final.ckpt").string();
  if (!options.resume && fs::exists(checkpoint)) {
    throw BadInputError(checkpoint +
                        " exists: pass --resume to continue that run, or "
                        "choose another --out (nothing was overwritten)");
  }
  if (options.resume && !fs::exists(checkpoint)) {
    throw BadInputError(checkpoint + ": no checkpoint to resume from");
  }

  TrainResult result;
  const bool pendulum = config.train.env == "pendulum";
  std::shared_ptr<const QuadrotorModel> model =
      pendulum ? nullptr : LoadModel(config.env, options.models);
  std::unique_ptr<DroneVecEnv> clover;
  std::unique_ptr<CurvesRecorder> recorder;  // of the Clover's steps
  std::unique_ptr<pendulum::PendulumVecEnv> pend;
  core::VectorEnv* env;
  if (pendulum) {
    pend = std::make_unique<pendulum::PendulumVecEnv>(config.pendulum);
    env = pend.get();
  } else {
    CheckVecEnvMemory(*model, config.env, config.env.vec_env.num_envs);
    clover = std::make_unique<DroneVecEnv>(model, config.env);
    recorder = std::make_unique<CurvesRecorder>(*clover, &result.curves);
    env = clover.get();
  }
  auto write_env = [&](std::ostream& out) {
    if (pend) {
      pend->WriteState(out);
    } else {
      clover->WriteState(out);
      recorder->WriteState(out);
    }
  };

  std::shared_ptr<agents::PpoTrainer> trainer;
  if (options.resume) {
    const std::string stored = ReadCheckpointFile(checkpoint, [&](std::istream& in) {
      trainer = std::make_shared<agents::PpoTrainer>(agents::PpoTrainer::FromCheckpoint(in));
      if (pend) {
        pend->ReadState(in);
      } else {
        clover->ReadState(in);
        recorder->ReadState(in);
      }
      BinaryReader reader(in);
      result.curves.Read(reader);
    });
    if (TrainedPart(stored) != TrainedPart(config_toml)) {
      throw BadInputError(checkpoint +
                          " was written with another configuration (outside "
                          "[train]); resume with the run's own config");
    }
  } else {
    trainer = std::make_shared<agents::PpoTrainer>(env->observation_size(), env->action_size(),
                                                   env->num_envs(), config.ppo);
  }

  // A diverged update (NaN or infinite weights) ends the training with an error before it is
  // written anywhere: the last checkpoint stays the last good one.
  int64_t last_saved = options.resume ? trainer->timesteps() : -1;
  const auto check_finite = [&] {
    const std::string bad = agents::NonFinitePart(trainer->state());
    if (bad.empty()) return;
    throw std::runtime_error(fmt::format(
        "training diverged at {} timesteps: the policy's {} are no longer finite (NaN or "
        "infinity); nothing of it was written{}",
        trainer->timesteps(), bad,
        last_saved >= 0 ? fmt::format("; the last good checkpoint, {} at {} timesteps, is kept",
                                      checkpoint, last_saved)
                        : ""));
  };
  const auto save = [&](const std::string& path) {
    check_finite();
    last_saved = trainer->timesteps();
    WriteCheckpointFile(path, config_toml, [&](std::ostream& out) {
      trainer->Save(out);
      write_env(out);
      BinaryWriter writer(out);
      result.curves.Write(writer);
    });
  };
  const int64_t eval_every = config.train.eval_interval;
  const int64_t ckpt_every = config.train.checkpoint_interval;
  int64_t last = trainer->timesteps();
  trainer->Learn(*env, config.train.timesteps, [&](const agents::PpoStats& stats) {
    check_finite();
    result.curves.updates.push_back(stats);
    const int64_t now = stats.timesteps;
    if (eval_every > 0 && now / eval_every != last / eval_every) {
      result.curves.evaluations.push_back(
          {now, EvaluatePolicy(PolicyOf(trainer), config, model).summary});
    }
    if (ckpt_every > 0 && now / ckpt_every != last / ckpt_every) {
      save(checkpoint);
      if (!options.snapshot_dir.empty()) save(SnapshotFile(options.snapshot_dir, now));
    }
    last = now;
    if (options.on_update) options.on_update(stats);
    return true;
  });
  save(checkpoint);
  save(final_path);
  if (!options.snapshot_dir.empty()) {
    save(SnapshotFile(options.snapshot_dir, trainer->timesteps()));
  }
  result.final_evaluation = EvaluatePolicy(PolicyOf(trainer), config, model).summary;
  result.timesteps = trainer->timesteps();
  result.final_checkpoint = final_path;
  result.policy = trainer;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace airpilot
