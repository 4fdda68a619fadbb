// Training: resolved run config + output folder -> PPO on the Clover (gain policy, or velocity
// for pure-drl) or the pendulum -> periodic evaluations and checkpoints -> OUT/final.ckpt and
// the final evaluation. --resume continues from OUT/checkpoint.ckpt and ends where an
// uninterrupted run of the same seed ends.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "agents/ppo/ppo_trainer.h"
#include "experiments/config/env_setup.h"
#include "experiments/run/evaluation.h"
#include "experiments/run/policy_controller.h"
#include "experiments/run/training_curves.h"

namespace airpilot {

struct TrainOptions {
  std::string out_dir = "out";
  bool resume = false;
  std::function<void(const agents::PpoStats&)> on_update;  // progress, after every update
  std::shared_ptr<ModelCache> models;  // where the model is loaded from (a fresh load if empty)
  // Where every checkpoint is also kept as <timesteps>.ckpt (a sweep's training store); "": none.
  std::string snapshot_dir;
};

// The snapshot of `timesteps` in a snapshot folder.
std::string SnapshotFile(const std::string& dir, int64_t timesteps);

struct TrainResult {
  int64_t timesteps = 0;
  double wall_s = 0.0;
  EvaluationSummary final_evaluation;  // clover: the metrics; pendulum: mean_return only
  TrainingCurves curves;
  std::string final_checkpoint;
  std::shared_ptr<agents::PpoTrainer> policy;  // the trained policy
};

// config_toml must be the resolved config of `config` (it is stored in every checkpoint, and a
// resume refuses a checkpoint whose config differs outside [train]).
TrainResult RunTraining(const RunConfig& config, const std::string& config_toml,
                        const TrainOptions& options);

// A trained policy and the config it was trained with, from a checkpoint file.
struct LoadedPolicy {
  std::shared_ptr<agents::PpoTrainer> policy;
  std::string config_toml;
};
LoadedPolicy LoadPolicy(const std::string& checkpoint_path);

// The deterministic policy on the evaluation episodes of `config.train` (clover targets, or
// pendulum episodes for mean_return): the periodic and final evaluations of a training run, for
// our PPO and for SB3's (a Python policy through the bindings) alike.
// The clover's episodes fly together (EvaluateTogether): a one-row policy is called row by row,
// a batch policy once per agent step for the episodes still flying.
EvaluationResult EvaluatePolicy(const PolicyFunction& policy, const RunConfig& config,
                                std::shared_ptr<const QuadrotorModel> model);
EvaluationResult EvaluatePolicy(const BatchPolicyFunction& policy, const RunConfig& config,
                                std::shared_ptr<const QuadrotorModel> model);

}  // namespace airpilot
