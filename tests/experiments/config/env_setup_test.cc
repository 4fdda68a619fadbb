#include "experiments/config/env_setup.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiments/config/config_error.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/toml_writer.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

std::string WriteToml(const std::string& name, const std::string& text) {
  const auto path = airpilot::testing::TestTempFolder() / name;  // removed when the test ends
  std::ofstream(path) << text;
  return path.string();
}

std::string ErrorOf(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    LoadEnvConfig(path, sets);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

TEST(EnvSetupTest, DefaultsAreThePaperSetup) {
  const EnvConfig c = LoadEnvConfig("", {});
  EXPECT_EQ(c.task.first_target, (Vec3Param{5.0, 5.0, 1.5}));
  EXPECT_EQ(c.task.agent_rate_hz, 25.0);
  EXPECT_EQ(c.task.episode_steps, 1000);
  EXPECT_EQ(c.cascade.MPC_XY_P, 0.95);
  EXPECT_EQ(c.reward.variant, "paper");
}

TEST(EnvSetupTest, FileAndSetValuesLand) {
  const std::string path =
      WriteToml("ok.toml", "[cascade]\nMPC_XY_P = 1.2\n[task]\nfirst_target = [1, 2, 3]\n");
  const EnvConfig c = LoadEnvConfig(path, {"reward.variant=dense", "cascade.MPC_Z_P=1.5"});
  EXPECT_EQ(c.cascade.MPC_XY_P, 1.2);
  EXPECT_EQ(c.cascade.MPC_Z_P, 1.5);
  EXPECT_EQ(c.task.first_target, (Vec3Param{1.0, 2.0, 3.0}));
  EXPECT_EQ(c.reward.variant, "dense");
}

TEST(EnvSetupTest, UnknownKeyNamesFileLineAndNearbyKeys) {
  const std::string path = WriteToml("unknown.toml", "[cascade]\nMPC_XY_P = 1.0\nMPC_XY_PP = 2\n");
  const std::string e = ErrorOf(path);
  EXPECT_NE(e.find(path + ":3:1"), std::string::npos) << e;
  EXPECT_NE(e.find("MPC_XY_P"), std::string::npos) << e;
}

TEST(EnvSetupTest, RateThatDoesNotDivideIsBlamedOnItsLine) {
  const std::string path = WriteToml("rate.toml", "[task]\n\nagent_rate_hz = 30\n");
  const std::string e = ErrorOf(path);
  EXPECT_NE(e.find(path + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("task.agent_rate_hz"), std::string::npos) << e;
  const std::string s = ErrorOf("", {"cascade.position_loop_hz=300"});
  EXPECT_NE(s.find("--set cascade.position_loop_hz=300"), std::string::npos) << s;
}

TEST(EnvSetupTest, NegativeGainAndWrongTypeAreErrors) {
  EXPECT_NE(ErrorOf("", {"cascade.MPC_XY_VEL_P_ACC=-1"}).find("MPC_XY_VEL_P_ACC"),
            std::string::npos);
  EXPECT_NE(ErrorOf("", {"task.episode_steps=1.5"}).find("task.episode_steps"), std::string::npos);
  EXPECT_NE(ErrorOf("", {"task.action_mode=thrust"}).find("gains"), std::string::npos);
}

TEST(EnvSetupTest, UnusableModelIsAnErrorOnModelPath) {
  const std::string e = ErrorOf("", {"model.path=/nonexistent.xml"});
  EXPECT_NE(e.find("model.path"), std::string::npos) << e;
  EXPECT_NE(e.find("/nonexistent.xml"), std::string::npos) << e;
}

TEST(EnvSetupTest, ResolvedTomlLoadsBackToTheSameConfig) {
  EnvConfig c = LoadEnvConfig(
      "", {"cascade.MPC_XY_P=0.7", "disturbances.wind_mode=random", "task.tolerance=0.05"});
  std::vector<config::Section> sections = EnvSections(c);
  const std::string toml = config::ToToml(sections);
  const EnvConfig back = LoadEnvConfig(WriteToml("resolved.toml", toml), {});
  EnvConfig copy = back;
  std::vector<config::Section> back_sections = EnvSections(copy);
  EXPECT_EQ(config::ToToml(back_sections), toml);
  EXPECT_EQ(back.cascade.MPC_XY_P, 0.7);
  EXPECT_EQ(back.task.tolerance, 0.05);
}

}  // namespace
}  // namespace airpilot
