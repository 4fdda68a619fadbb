// EnvRegistry: an env's name (train.task) -> everything the layers above need of it: its config
// sections, the number of envs a run steps, its spec, a factory of its VectorEnv, how it is
// evaluated and the names of its metrics. The one list of envs that the CLI, training, sweeps,
// the results writer, the report and Python read; an env is never chosen by comparing names
// anywhere else. Adding a task: its own files and one line in BuiltinEnvs() (env_registry.cc);
// a test may add an entry to a registry of its own (RunConfig::registry).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "envs/core/env.h"
#include "envs/core/vec_env.h"
#include "envs/core/vector_env.h"
#include "envs/quadrotor_model.h"
#include "experiments/config/section.h"

namespace airpilot {

struct RunConfig;         // experiments/config/env_setup.h
struct EvaluationResult;  // experiments/run/evaluation.h

// rows observations -> rows actions, deterministic (experiments/run/policy_controller.h's
// BatchPolicyFunction).
using EnvBatchPolicy = std::function<void(const float* observations, int rows, float* actions)>;

// How the run layer evaluates a policy on an entry that brings no `evaluate` of its own.
enum class EvaluationKind {
  // train.eval_episodes episodes of one env seeded train.eval_seed: the mean return (any env).
  kEpisodeReturns,
  // The AirPilot legs: one-leg episodes to seeded targets, flown together, with their metrics
  // (experiments/run/evaluation.h EvaluateTogether; docs/metrics.md).
  kLegs,
};

struct EnvEntry {
  std::string name;                  // train.task's value
  std::vector<std::string> aliases;  // older names configs may still use (train.env's "clover")
  std::string doc;                   // one line, for listings and errors
  // Flies the drone: the run loads model.*, checks the envs' memory, and its infos are the
  // drone's (StepInfo: training curves file its episodes and legs).
  bool drone = true;
  // The entry's own config sections besides the drone's, bound to storage in the RunConfig (the
  // built-in ones: none for goto, [pendulum] is always read); may be empty.
  std::function<std::vector<config::Section>(RunConfig&)> sections;
  // How many envs a training steps, on how many threads, from which seed (env i: seed + i).
  std::function<core::VecEnvOptions(const RunConfig&)> vec_env_options;
  // The config keys ("section.key") those options come from, for callers that set them (Python's
  // make_vec_env); threads "" where the env has no such key (one thread).
  struct VecEnvKeys {
    std::string num_envs, threads, seed;
  } vec_env_keys;
  std::function<core::EnvSpec(const RunConfig&)> spec;  // of one env
  // `options.num_envs` envs seeded options.seed + i (a training's: vec_env_options; an
  // evaluation's: one); `model`: the drone's, null unless `drone`.
  std::function<std::unique_ptr<core::VectorEnv>(const RunConfig&,
                                                 std::shared_ptr<const QuadrotorModel> model,
                                                 const core::VecEnvOptions& options)>
      make_vec_env;
  EvaluationKind evaluation = EvaluationKind::kEpisodeReturns;
  // Overrides `evaluation` where set (defined by the task's own files, in the run layer or above).
  std::function<EvaluationResult(const EnvBatchPolicy& policy, const RunConfig& config,
                                 std::shared_ptr<const QuadrotorModel> model)>
      evaluate;
  // Its metric table: the EvaluationSummary members its evaluation fills, as the results file,
  // `--json` and the report name them (experiments/results/record_fields.h).
  std::vector<std::string> metrics;
};

class EnvRegistry {
 public:
  // Throws std::logic_error when the name or an alias is taken, or a function is missing.
  void Add(EnvEntry entry);
  // By name or alias; null when none has it.
  const EnvEntry* Find(std::string_view name) const;
  // Find, or a message listing the known names ("unknown task \"x\"; known: goto, pendulum").
  std::string UnknownMessage(std::string_view name) const;
  std::vector<std::string> Names() const;  // the entries' names, in registration order
  const std::vector<EnvEntry>& entries() const { return entries_; }

 private:
  std::vector<EnvEntry> entries_;
};

// The built-in envs: "goto" (the AirPilot point-to-point task on the drone; alias "clover", the
// name train.env gave it) and "pendulum" (Gymnasium's Pendulum-v1).
const EnvRegistry& BuiltinEnvs();

}  // namespace airpilot
