// The airpilot command as a user runs it: exit codes and messages of the contract.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "experiments/hdf5/h5.h"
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
// The models' folders copied into `dir` with the Clover's mass set to 1e-9 kg:
// airframes/clover4/scene.xml and scenes/empty_lab.xml there fly that drone.
void WriteDivergingModels(const std::filesystem::path& dir) {
  const std::filesystem::path models = std::filesystem::path(AIRPILOT_SOURCE_DIR) / "models";
  std::filesystem::create_directories(dir / "airframes/clover4");
  std::filesystem::create_directories(dir / "scenes");
  std::filesystem::copy(
      models / "airframes/clover4", dir / "airframes/clover4",
      std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  for (const char* scene : {"empty_lab.xml", "room_common.xml"}) {
    std::filesystem::copy_file(models / "scenes" / scene, dir / "scenes" / scene);
  }
  std::ifstream in(models / "airframes/clover4/clover4.xml");
  std::string drone((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string mass = "mass=\"1.5\"";
  ASSERT_NE(drone.find(mass), std::string::npos);
  drone.replace(drone.find(mass), mass.size(), "mass=\"1e-9\"");
  std::ofstream(dir / "airframes/clover4/clover4.xml") << drone;
}

TEST(CliTest, EvalOfADivergingModelReportsDivergenceNotAPerfectFlight) {
  airpilot::testing::TempDir dir("cli_diverging_model");
  WriteDivergingModels(dir.path());

  const CommandRun r =
      Airpilot("eval --controller px4-default --episodes 2 --json --set model.path=" +
               (dir / "airframes/clover4/scene.xml").string());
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

// A mission of that drone says it diverged, with no path error and no flown length (JSON null),
// in its output and in its file, rather than the numbers of a drone kilometres away.
TEST(CliTest, AMissionOfADivergingModelReportsDivergence) {
  airpilot::testing::TempDir dir("cli_diverging_mission");
  WriteDivergingModels(dir.path());
  const std::string scene = (dir / "scenes/empty_lab.xml").string();
  const CommandRun r =
      Airpilot("mission --controller px4-default --scene " + scene +
               " --goal 3,3,1.5 --json --out " + (dir / "m.h5").string() +
               " --set model.airframe_dir=" + (dir / "airframes/clover4").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* part :
       {"\"reached_goal\":false", "\"diverged\":true", "\"mean_path_error_m\":null",
        "\"max_path_error_m\":null", "\"flown_m\":null"}) {
    EXPECT_NE(r.output.find(part), std::string::npos) << part << " not in\n" << r.output;
  }
  airpilot::h5::File f = airpilot::h5::File::OpenReadOnly((dir / "m.h5").string());
  const std::vector<std::string> runs = f.root().OpenGroup("runs").Children();
  ASSERT_EQ(runs.size(), 1u);
  const airpilot::h5::Group mission =
      f.root().OpenGroup("runs").OpenGroup(runs[0]).OpenGroup("mission");
  EXPECT_EQ(mission.IntAttribute("diverged"), 1);
  EXPECT_TRUE(std::isnan(mission.DoubleAttribute("mean_path_error_m")));
  // The same mission with the real drone did not diverge.
  const CommandRun fine = Airpilot(
      "mission --controller px4-default --scene models/scenes/empty_lab.xml --goal 3,3,1.5 --json");
  ASSERT_EQ(fine.exit_code, 0) << fine.output;
  EXPECT_NE(fine.output.find("\"diverged\":false"), std::string::npos) << fine.output;
}

TEST(CliTest, BenchJsonHasTheRatesPerThreadCount) {
  const CommandRun r = Airpilot("bench --envs 2 --threads 2 --seconds 0.05 --repeats 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"\"env_steps_per_s\"", "\"physics_steps_per_s\"", "\"raw_mj_step_per_s\"",
                          "\"ratio\"", "\"threads\":2", "\"reference\":\"flight\""}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  }
  // The reference before 2026-12-19 stays available, for comparisons with older figures.
  const CommandRun hover =
      Airpilot("bench --envs 2 --threads 1 --seconds 0.05 --repeats 1 --json --reference hover");
  ASSERT_EQ(hover.exit_code, 0) << hover.output;
  EXPECT_NE(hover.output.find("\"reference\":\"hover\""), std::string::npos) << hover.output;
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
