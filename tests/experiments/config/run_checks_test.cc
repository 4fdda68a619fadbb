// The checks across sections of a run's config, through the loader as every command meets them:
// what they refuse, what they let through, and which input they blame.
#include "experiments/config/run_checks.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "experiments/config/config_error.h"
#include "experiments/config/env_setup.h"

namespace airpilot {
namespace {

std::string ErrorOf(const std::vector<std::string>& sets) {
  try {
    ReadRunConfig("", sets);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RunChecksTest, AFixedTargetMustLieInsideTheArena) {
  EXPECT_EQ(ErrorOf({"evaluation.targets=fixed", "evaluation.target=[15, 1, 1]"}),
            "--set evaluation.target=[15, 1, 1]: evaluation.target: (15, 1, 1) is outside the "
            "arena task.arena_min..task.arena_max = (-5, -5, 0)..(15, 15, 6) (every episode of "
            "evaluation.targets = \"fixed\" flies to it)");
  // Random targets never fly to it; a bigger arena takes it.
  EXPECT_EQ(ErrorOf({"evaluation.target=[15, 1, 1]"}), "");
  EXPECT_EQ(ErrorOf({"evaluation.targets=fixed", "evaluation.target=[15, 1, 1]",
                     "task.arena_max=[16, 15, 6]"}),
            "");
  // Shrinking the arena is what breaks the default target: that --set is named.
  EXPECT_NE(ErrorOf({"evaluation.targets=fixed", "task.arena_max=[4, 15, 6]",
                     "task.first_target=[1, 1, 1.5]", "task.target_box_max=[3, 6, 2.5]"})
                .find("--set task.arena_max=[4, 15, 6]: evaluation.target"),
            std::string::npos);
}

TEST(RunChecksTest, FixedPidGainsMustLieInTheEnvsGainRange) {
  EXPECT_EQ(ErrorOf({"run.controller=fixed-pid", "baselines.kd=2.5"}),
            "--set baselines.kd=2.5: baselines.kd: 2.5 is outside task.kd_min..task.kd_max = [0, "
            "2], the env's gain range that fixed-pid flies in");
  EXPECT_NE(ErrorOf({"run.controller=tuned-pid", "task.ki_max=0.1", "baselines.ki=0.15"})
                .find("--set baselines.ki=0.15: baselines.ki"),
            std::string::npos);
  // The policy controllers and px4-default do not fly these gains.
  EXPECT_EQ(ErrorOf({"run.controller=px4-default", "baselines.kd=2.5"}), "");
  EXPECT_EQ(ErrorOf({"baselines.kd=2.5"}), "");
}

}  // namespace
}  // namespace airpilot
