// Flags are input: every numeric flag of every subcommand is checked like the config key it stands
// for (or, without a key, by a range that refuses NaN), and a bad one exits 2 with a message that
// names the flag as typed and the key, before anything is flown or trained.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/airpilot_command.h"

namespace {

using airpilot::testing::Airpilot;
using airpilot::testing::CommandRun;
using airpilot::testing::ExpectBadInput;

TEST(FlagOverridesTest, EvalTargetMustBeFiniteAndInsideTheArena) {
  ExpectBadInput("eval --target nan,1,1", {"--target nan,1,1: evaluation.target[0]", "not finite"});
  ExpectBadInput("eval --target 1,inf,1", {"--target 1,inf,1: evaluation.target[1]"});
  ExpectBadInput("eval --target 1000,1,1",
                 {"--target 1000,1,1: evaluation.target", "outside the arena",
                  "task.arena_min..task.arena_max = (-5, -5, 0)..(15, 15, 6)"});
  // The arena is the config's: a bigger one takes the same target.
  const CommandRun bigger = Airpilot(
      "eval --target 20,1,1 --set 'task.arena_max=[30,30,6]' --episodes 1 "
      "--set task.episode_steps=60");
  EXPECT_EQ(bigger.exit_code, 0) << bigger.output;
  ExpectBadInput("eval --target 1,x,1", {"--target 1,x,1: evaluation.target", "cannot read"});
}

TEST(FlagOverridesTest, EvalWindSeedAndEpisodesFollowTheirKeys) {
  ExpectBadInput("eval --wind nan", {"--wind nan: disturbances.wind_speed_max", "not finite"});
  ExpectBadInput("eval --wind -1", {"--wind -1: disturbances.wind_speed_max", "out of range"});
  ExpectBadInput("eval --wind 31", {"--wind 31: disturbances.wind_speed_max", "[0, 30]"});
  ExpectBadInput("eval --seed -1", {"--seed -1: evaluation.seed", "out of range"});
  ExpectBadInput("eval --seed 1.5", {"--seed 1.5: evaluation.seed", "expected int"});
  ExpectBadInput("eval --episodes 0", {"--episodes 0: evaluation.episodes", "out of range"});
}

TEST(FlagOverridesTest, ATargetInsideTheArenaFliesThere) {
  const CommandRun r = Airpilot(
      "eval --controller px4-default --target 1,0,1 --episodes 1 --seed 7 --wind 0 --json "
      "--set task.episode_steps=300");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"episodes\":1,"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"seed\":7,"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"settled\":true"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("null"), std::string::npos) << r.output;
}

TEST(FlagOverridesTest, TrainFlagsFollowTheirKeysAndAreNamedOnce) {
  const CommandRun r = Airpilot("train --seed -1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // --seed stands for three keys; it is reported once, on the first.
  EXPECT_NE(r.output.find("--seed -1: ppo.seed"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("vec_env.seed"), std::string::npos) << r.output;
  ExpectBadInput("train --timesteps 0", {"--timesteps 0: train.timesteps", "out of range"});
  ExpectBadInput("train --threads 0", {"--threads 0: vec_env.threads"});
  ExpectBadInput("train --env moon", {"--env moon: train.env", "clover"});
}

TEST(FlagOverridesTest, PlanAndMissionFlagsFollowTheirKeys) {
  const std::string scene = " --scene models/scenes/empty_lab.xml";
  ExpectBadInput("plan" + scene + " --resolution nan",
                 {"--resolution nan: planner.resolution", "not finite"});
  ExpectBadInput("plan" + scene + " --resolution -0.1", {"--resolution -0.1: planner.resolution"});
  ExpectBadInput("plan" + scene + " --start nan,1,1", {"--start nan,1,1: mission.start[0]"});
  ExpectBadInput("mission --controller fixed-pid" + scene + " --goal 1,1,inf",
                 {"--goal 1,1,inf: mission.goal[2]"});
  ExpectBadInput("mission --controller fixed-pid" + scene + " --seed -1",
                 {"--seed -1: mission.seed", "out of range"});
}

TEST(FlagOverridesTest, MissionNeedsAController) {
  ExpectBadInput("mission --scene models/scenes/empty_lab.xml", {"--controller is required"});
}

TEST(FlagOverridesTest, BenchAndSweepFlagsRefuseNaN) {
  ExpectBadInput("bench --seconds nan", {"--seconds", "not finite"});
  ExpectBadInput("bench --envs 0", {"--envs 0: vec_env.num_envs", "out of range"});
  ExpectBadInput("bench --threads 0", {"--threads 0: vec_env.threads"});
  ExpectBadInput("bench --reference level", {"--reference", "level not in {flight,hover}"});
  ExpectBadInput("sweep x.toml --commit-interval nan", {"--commit-interval", "not finite"});
}

// The fixed gains must lie in the env's gain range; the message names the key and the --set.
TEST(FlagOverridesTest, FixedPidGainsOutsideTheEnvRangeNameTheKeyAndTheSet) {
  ExpectBadInput("eval --controller fixed-pid --set baselines.kp=5",
                 {"--set baselines.kp=5: baselines.kp", "task.kp_min..task.kp_max = [0.1, 3]"});
  // A cross-key error blames the input that caused it, not "(default)".
  const CommandRun r = Airpilot("eval --controller fixed-pid --set task.kp_max=0.5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--set task.kp_max=0.5: baselines.kp"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("(default)"), std::string::npos) << r.output;
  // Other controllers do not fly those gains.
  EXPECT_EQ(Airpilot("config --set baselines.kp=5").exit_code, 0);
}

TEST(FlagOverridesTest, CrossKeyErrorsBlameTheSetThatCausedThem) {
  ExpectBadInput("config --set task.episode_steps=10",
                 {"--set task.episode_steps=10: task.settle_steps"});
  ExpectBadInput("config --set 'task.arena_max=[3,3,3]'",
                 {"--set task.arena_max=[3,3,3]: task.first_target"});
  EXPECT_EQ(Airpilot("config --set task.episode_steps=10").output.find("(default)"),
            std::string::npos);
}

}  // namespace
