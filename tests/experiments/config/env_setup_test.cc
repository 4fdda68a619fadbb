#include "experiments/config/env_setup.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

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

// A copy of the Clover's MJCF (scene and drone) in a folder of its own, with <option timestep>
// replaced; returns the scene's path.
std::string ModelWithTimestep(const std::string& folder, const std::string& timestep) {
  namespace fs = std::filesystem;
  const fs::path dir = airpilot::testing::TestTempFolder() / folder;  // removed when the test ends
  fs::create_directories(dir);
  const fs::path source = fs::path(AIRPILOT_SOURCE_DIR) / "models/airframes/clover4";
  fs::copy_file(source / "scene.xml", dir / "scene.xml", fs::copy_options::overwrite_existing);
  std::ifstream in(source / "clover4.xml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string original = "timestep=\"0.002\"";
  const size_t at = text.find(original);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, original.size(), "timestep=\"" + timestep + "\"");
  std::ofstream(dir / "clover4.xml") << text;
  return (dir / "scene.xml").string();
}

// The model's timestep is bounded by the physics steps an agent step may take
// (kMaxPhysicsStepsPerAgentStep): beyond it, or not positive, it is an error on model.path that
// names the file and the timestep, blamed on the --set (or the file line) that chose the model.
TEST(EnvSetupTest, ATimestepBeyondTheStepBoundIsAnErrorOnTheModelFile) {
  const std::string tiny = ModelWithTimestep("tiny_timestep", "1e-12");
  std::string e = ErrorOf("", {"model.path=" + tiny});
  EXPECT_NE(e.find("--set model.path=" + tiny + ": model.path: " + tiny +
                   " (or a file it includes): <option timestep=\"1e-12\">"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("<option timestep=\"1e-12\">"), std::string::npos) << e;
  EXPECT_NE(e.find("4e+10 physics steps per agent step"), std::string::npos) << e;
  EXPECT_NE(e.find("more than the 1000 allowed"), std::string::npos) << e;
  EXPECT_EQ(e.find("(default)"), std::string::npos) << e;
  // Named in a config file: that file's line is blamed.
  const std::string toml = WriteToml("tiny_model.toml", "[model]\npath = \"" + tiny + "\"\n");
  e = ErrorOf(toml);
  EXPECT_NE(e.find(toml + ":2"), std::string::npos) << e;
  EXPECT_NE(e.find("<option timestep=\"1e-12\">"), std::string::npos) << e;
  for (const char* zero : {"0", "-0.002"}) {
    e = ErrorOf("", {"model.path=" + ModelWithTimestep("zero_timestep", zero)});
    EXPECT_NE(e.find("must be finite and > 0"), std::string::npos) << e;
    EXPECT_NE(e.find("--set model.path="), std::string::npos) << e;
    EXPECT_EQ(e.find("physics_rate_hz"), std::string::npos) << e;  // no key of the config
    EXPECT_EQ(e.find("(default)"), std::string::npos) << e;
  }
  // Just inside the bound: 1000 physics steps per agent step (25 kHz at 25 Hz) loads; a slower
  // agent rate then takes it beyond, blamed on whichever input came last.
  const std::string edge = ModelWithTimestep("edge_timestep", "4e-05");
  const EnvConfig c = LoadEnvConfig("", {"model.path=" + edge});
  EXPECT_EQ(c.model.path, edge);
  e = ErrorOf("", {"model.path=" + edge, "task.agent_rate_hz=20", "cascade.position_loop_hz=100"});
  EXPECT_NE(e.find("--set task.agent_rate_hz=20: model.path: " + edge), std::string::npos) << e;
  EXPECT_NE(e.find("1250 physics steps per agent step"), std::string::npos) << e;
}

// A check that compares a key with the physics rate (the loop rates, the latency) names the model
// file whose timestep gives that rate, and blames the --set that chose the model, not "(default)".
TEST(EnvSetupTest, RateErrorsFromTheModelsTimestepNameTheModelFile) {
  const std::string model = ModelWithTimestep("slow_timestep", "0.003");
  std::string e = ErrorOf("", {"model.path=" + model});
  EXPECT_NE(e.find("--set model.path=" + model +
                   ": cascade.rate_loop_hz: must be <= the physics "
                   "rate 333.333333 Hz (the physics rate is 1 / <option timestep=\"0.003\"> of " +
                   model + ", model.path)"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find("(default)"), std::string::npos) << e;
  // The default model's rate with a latency that is no whole number of its steps: the latency's
  // --set is the later input, and the model file is still named.
  e = ErrorOf("", {"disturbances.latency_s=0.003"});
  EXPECT_NE(e.find("--set disturbances.latency_s=0.003: disturbances.latency_s:"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("models/airframes/clover4/scene.xml, model.path)"), std::string::npos) << e;
  // A rate check that does not involve the physics rate names no model file.
  e = ErrorOf("", {"task.agent_rate_hz=30"});
  EXPECT_EQ(e.find("timestep"), std::string::npos) << e;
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
