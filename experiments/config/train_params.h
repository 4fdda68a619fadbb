// TrainParams: what `airpilot train` runs under [train]: which env, the step budget, and when to
// evaluate and checkpoint.
#pragma once

#include <string>
#include <vector>

#include "common/params.h"

namespace airpilot {

struct TrainParams {
  // The env registry's name of what is trained (experiments/config/env_registry.h); empty:
  // train.env's. train.env is the key before it (clover = goto, pendulum), kept as it was.
  std::string task;
  std::string env = "clover";       // clover | pendulum
  std::string learner = "ppo";      // ppo (ours, C++) | sb3 (Stable-Baselines3, a Python child)
  int timesteps = 20000;            // env steps in all (the paper's budget)
  int checkpoint_interval = 10240;  // env steps between checkpoints (0: only at the end)
  int eval_interval = 10240;        // env steps between evaluations (0: only the final one)
  int eval_episodes = 10;           // per evaluation (the pendulum's mean_return is over these)
  int eval_seed = 1000;             // the fixed, seeded evaluation targets

  void Describe(ParamList& p) {
    p.AddChoice("env", env, {"clover", "pendulum"}, "environment to train on");
    p.AddOptional("task", task,
                  "the task trained and evaluated, by its env registry name (goto: the AirPilot "
                  "point-to-point task; pendulum; an unknown name lists the known ones); empty: "
                  "train.env's (clover: goto), and left out of the resolved config");
    p.AddChoice("learner", learner, {"ppo", "sb3"},
                "who trains the policy of a run: our PPO, or Stable-Baselines3's PPO in a Python "
                "child (python3 -m airpilot.sb3_run) with the same [ppo] keys");
    p.Add("timesteps", timesteps, "steps", 1, 2e9, "env steps in all, all envs together");
    p.Add("checkpoint_interval", checkpoint_interval, "steps", 0, 2e9,
          "env steps between checkpoints, taken after an update (0: only at the end)");
    p.Add("eval_interval", eval_interval, "steps", 0, 2e9,
          "env steps between evaluations of the deterministic policy (0: only at the end)");
    p.Add("eval_episodes", eval_episodes, "", 1, 1e6, "episodes per evaluation");
    p.Add("eval_seed", eval_seed, "", 0, 2147483647, "seed of the evaluation targets and envs");
  }
  std::vector<ParamError> Validate() const { return {}; }
};

}  // namespace airpilot
