#include "experiments/run/baselines.h"

#include <gtest/gtest.h>

#include "experiments/config/controllers.h"
#include "experiments/config/env_setup.h"
#include "experiments/run/evaluation.h"

namespace airpilot {
namespace {

std::shared_ptr<const CloverModel> Model(const EnvConfig& c) { return LoadModel(c); }

// Every fixed baseline reaches a target in calm air.
TEST(BaselinesTest, EachFixedBaselineReachesATargetInCalmAir) {
  RunConfig config = LoadRunConfig("", {"baselines.tune_budget=8", "baselines.tune_targets=2"});
  const auto model = Model(config.env);
  for (const std::string& name : ControllerNames(/*with_policy=*/false)) {
    EnvConfig env = config.env;
    env.task.action_mode = FindController(name).action_mode;
    const EvaluationResult r =
        Evaluate(model, env, MakeBaseline(name, model, env, config.baselines), 2, 7);
    EXPECT_EQ(r.summary.success_rate, 1.0) << name;
    EXPECT_LT(r.summary.nav_error_m, 0.1) << name;
  }
}

// tuned-pid is never worse than fixed-pid's defaults on its own training targets.
TEST(BaselinesTest, TunedPidIsNeverWorseThanTheDefaultsOnItsTrainingTargets) {
  RunConfig config = LoadRunConfig("", {"baselines.tune_budget=24", "baselines.tune_targets=2",
                                        "baselines.tune_population=8", "baselines.tune_elites=2"});
  const auto model = Model(config.env);
  const agents::GainTunerResult tuned = TunePidGains(model, config.env, config.baselines);
  EnvConfig env = config.env;
  env.task.action_mode = "gains";
  const EvaluationResult defaults =
      Evaluate(model, env, MakeBaseline("fixed-pid", model, env, config.baselines),
               config.baselines.tune_targets, static_cast<uint64_t>(config.baselines.tune_seed));
  const double default_score =
      defaults.summary.effective_speed_mps - 0.1 * defaults.summary.nav_error_m;
  EXPECT_GE(tuned.best_score, default_score);
  EXPECT_EQ(tuned.evaluations, 24);
}

}  // namespace
}  // namespace airpilot
