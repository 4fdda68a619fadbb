#include "experiments/run/baselines.h"

#include <gtest/gtest.h>

#include "experiments/config/controllers.h"
#include "experiments/config/env_setup.h"
#include "experiments/run/evaluation.h"

namespace airpilot {
namespace {

std::shared_ptr<const QuadrotorModel> Model(const EnvConfig& c) { return LoadModel(c); }

// Every fixed baseline (px4-default and tuned-pid among them) reaches a target in calm air, on
// every shipped airframe (models/airframes), each with its own PX4 parameters and tuning.
class BaselinesAirframeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BaselinesAirframeTest, EachFixedBaselineReachesATargetInCalmAir) {
  RunConfig config = ReadRunConfig(
      "", {"baselines.tune_budget=8", "baselines.tune_targets=2", "model.airframe=" + GetParam()});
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

INSTANTIATE_TEST_SUITE_P(Airframes, BaselinesAirframeTest,
                         ::testing::Values("clover4", "x500", "iris"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// tuned-pid is never worse than fixed-pid's defaults on its own training targets.
TEST(BaselinesTest, TunedPidIsNeverWorseThanTheDefaultsOnItsTrainingTargets) {
  RunConfig config = ReadRunConfig("", {"baselines.tune_budget=24", "baselines.tune_targets=2",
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

// paper-pid without a limit on its error integral winds up on the way to (5, 5, 1.5) and
// overshoots by metres, as the paper's Fig. 11/12 PID does; the same gains with a 1 m s limit
// overshoot less and settle sooner.
TEST(BaselinesTest, PaperPidOvershootsMoreWithAnUnlimitedIntegral) {
  RunConfig config = ReadRunConfig("", {});
  const auto model = Model(config.env);
  EnvConfig env = config.env;
  env.task.action_mode = FindController("paper-pid").action_mode;
  const Eigen::Vector3d target(5.0, 5.0, 1.5);
  auto fly = [&](double integral_limit) {
    BaselineParams p = config.baselines;
    p.paper_pid.integral_limit = integral_limit;
    return Evaluate(model, env, MakeBaseline("paper-pid", model, env, p), 1, 0, target).summary;
  };
  const EvaluationSummary unlimited = fly(0.0), limited = fly(1.0);
  EXPECT_GT(unlimited.overshoot_m, 1.5);
  EXPECT_GT(unlimited.overshoot_m, 1.5 * limited.overshoot_m);
  EXPECT_GT(unlimited.settling_time_s, limited.settling_time_s);
}

// task.velocity_norm = per_axis lets the fixed PID fly faster on the (5, 5) diagonal: each
// horizontal component may approach 1 m/s instead of the speed.
TEST(BaselinesTest, PerAxisNormalisationIsFasterOnTheDiagonal) {
  RunConfig config = ReadRunConfig("", {});
  const auto model = Model(config.env);
  const Eigen::Vector3d target(5.0, 5.0, 1.5);
  auto speed = [&](const std::string& norm) {
    EnvConfig env = config.env;
    env.task.velocity_norm = norm;
    return Evaluate(model, env, MakeBaseline("fixed-pid", model, env, config.baselines), 1, 0,
                    target)
        .summary.effective_speed_mps;
  };
  EXPECT_GT(speed("per_axis"), 1.15 * speed("vector"));
}

}  // namespace
}  // namespace airpilot
