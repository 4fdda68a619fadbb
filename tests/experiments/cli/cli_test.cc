// The airpilot command as a user runs it: exit codes and messages of the contract.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/airpilot_command.h"
#include "tests/support/temp_dir.h"

namespace {

using airpilot::testing::Airpilot;
using airpilot::testing::CommandRun;
using airpilot::testing::Sh;

TEST(CliTest, HelpSucceeds) {
  const CommandRun r = Airpilot("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("bench"), std::string::npos);
  EXPECT_EQ(Airpilot("bench --help").exit_code, 0);
  EXPECT_EQ(Airpilot("eval --help").exit_code, 0);
}

TEST(CliTest, UnknownFlagIsBadInput) {
  EXPECT_EQ(Airpilot("eval --no-such-flag").exit_code, 2);
  EXPECT_EQ(Airpilot("eval --controller nobody").exit_code, 2);
  EXPECT_EQ(Airpilot("no-such-command").exit_code, 2);
}

TEST(CliTest, BadSetIsBadInputNamingTheArgument) {
  const CommandRun r = Airpilot("config --set cascade.MPC_XY_P=abc");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--set cascade.MPC_XY_P=abc"), std::string::npos) << r.output;
}

TEST(CliTest, MissingModelIsBadInputNamingTheFile) {
  const CommandRun r = Airpilot("bench --model /nonexistent/model.xml --seconds 0.01");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent/model.xml"), std::string::npos) << r.output;
}

TEST(CliTest, ModelWithoutTheNeededElementsIsBadInput) {
  const auto path = airpilot::testing::TestTempFolder() / "box.xml";
  std::ofstream(path) << "<mujoco><worldbody><body name=\"box\"><freejoint/>"
                         "<geom type=\"box\" size=\"0.1 0.1 0.1\"/></body></worldbody></mujoco>";
  const CommandRun r = Airpilot("eval --set model.path=" + path.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("body named 'clover4'"), std::string::npos) << r.output;
}

TEST(CliTest, EvalPrintsThePaperMetricsAsJson) {
  const CommandRun r = Airpilot(
      "eval --controller px4-default --target 2,0,1 --episodes 2 --json "
      "--set task.episode_steps=300");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"\"nav_error_m\"", "\"effective_speed_mps\"", "\"settling_time_s\"",
                          "\"overshoot_m\"", "\"energy_j\"", "\"max_tilt_deg\"", "\"crashed\""}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  }
  EXPECT_NE(r.output.find("\"settled\":true"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"success_rate\":1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"legs\":2"), std::string::npos) << r.output;
}

// A drone of 1e-9 kg: the first thrust throws it kilometres in one step and the physics diverge.
// The evaluation must say so (every leg diverged, no navigation error), not report 0 legs with a
// navigation error of 0 and no crash, as if the flight were perfect.
TEST(CliTest, EvalOfADivergingModelReportsDivergenceNotAPerfectFlight) {
  airpilot::testing::TempDir dir("cli_diverging_model");
  const std::string models = std::string(AIRPILOT_SOURCE_DIR) + "/models/clover4/";
  std::filesystem::copy_file(models + "scene.xml", dir / "scene.xml");
  std::ifstream in(models + "clover4.xml");
  std::string drone((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string mass = "mass=\"1.5\"";
  ASSERT_NE(drone.find(mass), std::string::npos);
  drone.replace(drone.find(mass), mass.size(), "mass=\"1e-9\"");
  std::ofstream(dir / "clover4.xml") << drone;

  const CommandRun r =
      Airpilot("eval --controller px4-default --episodes 2 --json --set model.path=" +
               (dir / "scene.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"legs\":2,"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"diverged_rate\":1,"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"success_rate\":0,"), std::string::npos) << r.output;
  // No navigation error at all (JSON null), in the summary and in each leg, never 0.
  EXPECT_EQ(r.output.find("\"nav_error_m\":0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"nav_error_m\":null"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"diverged\":true"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\"diverged\":false"), std::string::npos) << r.output;
}

TEST(CliTest, BenchJsonHasTheRatesPerThreadCount) {
  const CommandRun r = Airpilot("bench --envs 2 --threads 2 --seconds 0.05 --repeats 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"\"env_steps_per_s\"", "\"physics_steps_per_s\"", "\"raw_mj_step_per_s\"",
                          "\"ratio\"", "\"threads\":2"}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  }
}

TEST(CliTest, ConfigPrintsTomlThatLoadsBack) {
  const CommandRun r = Airpilot("config --set reward.variant=energy");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto path = airpilot::testing::TestTempFolder() / "resolved.toml";
  std::ofstream(path) << r.output;
  const CommandRun again = Airpilot("config --config " + path.string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(again.output, r.output);
}

// Output that cannot be written (here /dev/full: every write fails with ENOSPC) is a failure naming
// stdout and the cause, never a silent exit 0: short output that only fails at the final flush
// (eval --json, config) as much as long output whose writes fail on the way (metrics).
TEST(CliTest, AFullStdoutIsAFailureNamingStdout) {
  for (const std::string args :
       {"eval --episodes 1 --set task.episode_steps=60 --json", "config", "metrics"}) {
    const CommandRun r =
        Sh("{ " + std::string(AIRPILOT_BINARY_DIR) + "/bin/airpilot " + args + " >/dev/full; }");
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("cannot write to stdout: No space left on device"), std::string::npos)
        << args << "\n"
        << r.output;
  }
}

// docs/metrics.md carries the metric tables: they must be the code's one metric table.
TEST(CliTest, MetricsDocIsCurrent) {
  const CommandRun r = Airpilot("metrics");
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_NE(r.output.find("| `nav_error_m` |"), std::string::npos) << r.output;
  std::ifstream in(std::string(AIRPILOT_SOURCE_DIR) + "/docs/metrics.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(doc.find(r.output), std::string::npos)
      << "regenerate the tables with: scripts/update_docs.sh";
}

}  // namespace

namespace {

// docs/configuration.md carries the parameter table: it must be what the code describes.
TEST(CliTest, ConfigurationDocIsCurrent) {
  const CommandRun r = Airpilot("config --markdown");
  ASSERT_EQ(r.exit_code, 0);
  std::ifstream in(std::string(AIRPILOT_SOURCE_DIR) + "/docs/configuration.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(doc.find(r.output), std::string::npos)
      << "regenerate the table with: build/bin/airpilot config --markdown";
}

}  // namespace
