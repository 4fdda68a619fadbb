// RunParams and EvaluationParams: what one experiment run is, under [run] (the controller it
// evaluates and its seed) and [evaluation] (the episodes it is judged on and what is stored).
#pragma once

#include <string>
#include <vector>

#include "common/params.h"
#include "experiments/config/controllers.h"

namespace airpilot {

struct RunParams {
  std::string controller = "airpilot";
  int seed = 0;  // one seed for the policy, the training envs and the evaluation targets

  void Describe(ParamList& p) {
    p.AddChoice("controller", controller, ControllerNames(),
                "the controller a run evaluates; " + JoinNames(ControllerNames(true)) +
                    " train a policy first ([train], [ppo]); task.action_mode follows the "
                    "controller");
    p.Add("seed", seed, "", 0, 2147483647,
          "sets ppo.seed, vec_env.seed, pendulum.seed and baselines.tune_seed, and offsets "
          "evaluation.seed");
  }
  std::vector<ParamError> Validate() const { return {}; }
};

struct EvaluationParams {
  int episodes = 10;  // one leg each, from task.start
  int seed = 1000;    // targets of episode k drawn from (seed + run.seed, k)
  std::string targets = "random";
  Vec3Param target = {5.0, 5.0, 1.5};  // the paper's, for targets = "fixed"
  int trajectories = 2;  // evaluation episodes whose flights are stored (the first ones)

  void Describe(ParamList& p) {
    p.Add("episodes", episodes, "", 1, 1e6, "evaluation episodes of a run, one leg each");
    p.Add("seed", seed, "", 0, 1e9,
          "evaluation seed; a run uses seed + run.seed, so every controller of one run seed "
          "flies the same targets (paired comparisons)");
    p.AddChoice("targets", targets, {"random", "fixed"},
                "random: seeded targets in task.target_box_*; fixed: every episode flies to "
                "evaluation.target");
    p.Add("target", target, "m", -1e3, 1e3, "the target of targets = \"fixed\" (ENU)");
    p.Add("trajectories", trajectories, "", 0, 1e6,
          "evaluation episodes (the first ones) whose flights are stored in the HDF5 file");
  }
  std::vector<ParamError> Validate() const { return {}; }
};

}  // namespace airpilot
