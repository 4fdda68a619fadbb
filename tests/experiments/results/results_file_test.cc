// The results file: a RunRecord with every part written and read back field by field, a
// failed run without data, the header, and an atomic write that leaves no temporary behind.
#include "experiments/results/results_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "common/errors.h"
#include "experiments/results/record_fields.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

RunRecord FullRecord() {
  RunRecord r;
  r.id = "00112233aabbccdd";
  r.index = 3;
  r.status = RunStatus::kComplete;
  r.controller = "airpilot";
  r.seed = 2;
  r.axes = {{"reward.variant", "dense"}, {"run.seed", "2"}};
  r.config_toml = "[run]\ncontroller = \"airpilot\"\n";
  r.inputs = "0123456789abcdef models/a.xml\nfedcba9876543210 models/b.xml\n";
  r.wall_s = 1.5;
  LegMetrics leg;
  leg.target = {5, 5, 1.5};
  leg.settled = true;
  leg.settling_time_s = 7.25;
  leg.effective_speed_mps = 0.97;
  leg.crashed = false;
  LegMetrics unsettled;
  unsettled.settled = false;  // settling time stays infinite
  unsettled.diverged = true;  // and its errors NaN
  unsettled.nav_error_m = unsettled.final_error_m = std::numeric_limits<double>::quiet_NaN();
  unsettled.invalid_actions = 4;
  r.evaluation.legs = {leg, unsettled};
  r.evaluation.returns = {10.5, -3.0};
  r.evaluation.summary.legs = 2;
  r.evaluation.summary.effective_speed_mps = 0.485;
  r.evaluation.summary.diverged_rate = 0.5;
  r.evaluation.summary.invalid_action_rate = 0.5;
  TrainingCurves c;
  c.episodes.push_back({512, 0, 42.0, 250});
  LegRecord lr;
  lr.timestep = 300;
  lr.leg = leg;
  lr.mean_kp = 1.25;
  c.legs.push_back(lr);
  EvalRecord er;
  er.timestep = 2048;
  er.summary.nav_error_m = 0.125;
  c.evaluations.push_back(er);
  agents::PpoStats u;
  u.timesteps = 2048;
  u.approx_kl = 0.01;
  c.updates.push_back(u);
  r.training = c;
  Trajectory t;
  t.controller = "airpilot";
  for (int i = 0; i < 3; ++i) {
    TrajectorySample s;
    s.time_s = 0.04 * (i + 1);
    s.position = {0.1 * i, 0.2 * i, 1.0};
    s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()));
    s.gains = {1.0 + i, 0.01, 0.2};
    s.motors = {0.5, 0.5, 0.5, 0.5 + 0.01 * i};
    s.wind = {1, 0, 0};
    t.samples.push_back(s);
  }
  t.planned_path = {{0, 0, 1}, {5, 5, 1.5}};
  r.trajectories = {t};
  r.trajectory_legs = {0};
  return r;
}

class ResultsFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() / ("results_test_" + std::to_string(::getpid()) + ".h5"))
                .string();
  }
  void TearDown() override { fs::remove(path_); }
  std::string path_;
};

TEST_F(ResultsFileTest, EveryPartOfARunRoundTrips) {
  ResultsHeader h;
  h.sweep_id = "feedfacefeedface";
  h.sweep_name = "test";
  h.sweep_config_toml = "[sweep]\n";
  h.software_version = SoftwareVersion();
  h.git_commit = GitCommit();
  h.runs_planned = 4;
  RunRecord failed;
  failed.id = "ffffffffffffffff";
  failed.index = 1;
  failed.status = RunStatus::kFailed;
  failed.error = "exit code 1: boom";
  failed.config_toml = "x";
  WriteResultsFileAtomically(path_, h, {FullRecord(), failed});
  for (const auto& entry : fs::directory_iterator(fs::path(path_).parent_path())) {
    EXPECT_EQ(entry.path().string().find(path_ + ".tmp"), std::string::npos) << entry.path();
  }

  h5::File f = h5::File::OpenReadOnly(path_);
  const h5::Group root = f.root();
  const ResultsHeader back = ReadHeader(root);
  EXPECT_EQ(back.sweep_id, h.sweep_id);
  EXPECT_EQ(back.runs_planned, 4);
  EXPECT_FALSE(back.git_commit.empty());
  EXPECT_EQ(RunIds(root),
            (std::vector<std::string>{"ffffffffffffffff", "00112233aabbccdd"}));  // by index

  const RunRecord r = ReadRun(root.OpenGroup("runs").OpenGroup("00112233aabbccdd"));
  const RunRecord w = FullRecord();
  EXPECT_EQ(r.index, 3);
  EXPECT_EQ(r.axes, w.axes);
  EXPECT_EQ(r.config_toml, w.config_toml);
  EXPECT_EQ(r.inputs, w.inputs);
  EXPECT_EQ(r.wall_s, 1.5);
  ASSERT_EQ(r.evaluation.legs.size(), 2u);
  EXPECT_EQ(r.evaluation.legs[0].target, w.evaluation.legs[0].target);
  EXPECT_EQ(r.evaluation.legs[0].settling_time_s, 7.25);
  EXPECT_TRUE(std::isinf(r.evaluation.legs[1].settling_time_s));
  EXPECT_FALSE(r.evaluation.legs[1].settled);
  EXPECT_FALSE(r.evaluation.legs[0].diverged);
  EXPECT_TRUE(r.evaluation.legs[1].diverged);
  EXPECT_TRUE(std::isnan(r.evaluation.legs[1].nav_error_m));
  EXPECT_EQ(r.evaluation.legs[1].invalid_actions, 4);
  EXPECT_EQ(r.evaluation.summary.diverged_rate, 0.5);
  EXPECT_EQ(r.evaluation.summary.invalid_action_rate, 0.5);
  EXPECT_EQ(r.evaluation.returns, w.evaluation.returns);
  EXPECT_EQ(r.evaluation.summary.effective_speed_mps, 0.485);
  ASSERT_TRUE(r.training.has_value());
  EXPECT_EQ(r.training->episodes[0].length, 250);
  EXPECT_EQ(r.training->legs[0].mean_kp, 1.25);
  EXPECT_EQ(r.training->legs[0].timestep, 300);
  EXPECT_EQ(r.training->evaluations[0].timestep, 2048);
  EXPECT_EQ(r.training->evaluations[0].summary.nav_error_m, 0.125);
  EXPECT_EQ(r.training->updates[0].approx_kl, 0.01);
  ASSERT_EQ(r.trajectories.size(), 1u);
  const Trajectory& t = r.trajectories[0];
  ASSERT_EQ(t.samples.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const TrajectorySample& a = t.samples[i];
    const TrajectorySample& b = w.trajectories[0].samples[i];
    EXPECT_EQ(a.time_s, b.time_s);
    EXPECT_EQ(a.position, b.position);  // bit for bit: the renderer replays these
    EXPECT_EQ(a.attitude.coeffs(), b.attitude.coeffs());
    EXPECT_EQ(a.gains, b.gains);
    EXPECT_EQ(a.motors, b.motors);
    EXPECT_EQ(a.wind, b.wind);
  }
  EXPECT_EQ(t.planned_path, w.trajectories[0].planned_path);

  const RunRecord fr = ReadRun(root.OpenGroup("runs").OpenGroup("ffffffffffffffff"));
  EXPECT_EQ(fr.status, RunStatus::kFailed);
  EXPECT_EQ(fr.error, "exit code 1: boom");
  EXPECT_FALSE(root.OpenGroup("runs").OpenGroup("ffffffffffffffff").Has("evaluation"));
}

// The status attribute keeps the strings of docs/hdf5.md ("complete", "failed"), and anything
// else stored there reads as a run without results.
TEST_F(ResultsFileTest, RunStatusIsStoredAsItsNameAndReadBack) {
  {
    h5::File f = h5::File::Create(path_);
    h5::Group done = f.root().CreateGroup("done");
    WriteRunStatus(done, RunStatus::kComplete);
    h5::Group failed = f.root().CreateGroup("failed");
    WriteRunStatus(failed, RunStatus::kFailed);
    f.root().CreateGroup("other").SetAttribute("status", "running");
    f.Commit();
  }
  h5::File f = h5::File::OpenReadOnly(path_);
  EXPECT_EQ(f.root().OpenGroup("done").StringAttribute("status"), "complete");
  EXPECT_EQ(f.root().OpenGroup("failed").StringAttribute("status"), "failed");
  EXPECT_EQ(ReadRunStatus(f.root().OpenGroup("done")), RunStatus::kComplete);
  EXPECT_EQ(ReadRunStatus(f.root().OpenGroup("failed")), RunStatus::kFailed);
  EXPECT_EQ(ReadRunStatus(f.root().OpenGroup("other")), RunStatus::kFailed);
}

// A file written before diverged_rate and invalid_action_rate existed still reads: the missing
// rates are NaN (unknown, which the report shows as n/a), never 0; a missing count is an error.
TEST_F(ResultsFileTest, ASummaryWithoutTheLaterRatesReadsThemAsUnknown) {
  // A run group as the earlier writer left it: every summary attribute but the two rates.
  const auto write = [&](const std::vector<std::string>& left_out) {
    h5::File f = h5::File::Create(path_);
    h5::Group run = f.root().CreateGroup("run");
    run.SetAttribute("id", "00112233aabbccdd");
    run.SetAttribute("index", 0);
    run.SetAttribute("status", "complete");
    run.SetAttribute("error", "");
    run.SetAttribute("controller", "px4-default");
    run.SetAttribute("seed", 0);
    run.SetAttribute("wall_s", 1.0);
    run.WriteString("config_toml", "x");
    run.CreateGroup("axes");
    h5::Group summary = run.CreateGroup("evaluation").CreateGroup("summary");
    for (const auto& field : SummaryFields()) {
      if (std::find(left_out.begin(), left_out.end(), field.name) == left_out.end()) {
        summary.SetAttribute(field.name, field.name == "effective_speed_mps" ? 0.485 : 1.0);
      }
    }
    f.Commit();
  };
  write({"diverged_rate", "invalid_action_rate"});
  {
    h5::File f = h5::File::OpenReadOnly(path_);
    const RunRecord r = ReadRun(f.root().OpenGroup("run"), /*with_data=*/false);
    EXPECT_TRUE(std::isnan(r.evaluation.summary.diverged_rate));
    EXPECT_TRUE(std::isnan(r.evaluation.summary.invalid_action_rate));
    EXPECT_EQ(r.evaluation.summary.effective_speed_mps, 0.485);
    EXPECT_EQ(r.evaluation.summary.crash_rate, 1.0);
  }
  fs::remove(path_);
  write({"legs"});
  h5::File f = h5::File::OpenReadOnly(path_);
  EXPECT_THROW(ReadRun(f.root().OpenGroup("run"), false), std::runtime_error);
}

TEST_F(ResultsFileTest, AFileOfAnotherKindIsRefused) {
  {
    h5::File f = h5::File::Create(path_);
    h5::Group root = f.root();
    root.SetAttribute("format", "something-else");
    f.Commit();
  }
  h5::File f = h5::File::OpenReadOnly(path_);
  EXPECT_THROW(ReadHeader(f.root()), BadInputError);
}

TEST_F(ResultsFileTest, ATrajectoryWithoutItsDatasetsIsRefused) {
  {
    h5::File f = h5::File::Create(path_);
    h5::Group root = f.root();
    h5::Group t = root.CreateGroup("leg_0");
    t.WriteDoubles("time", {0.04}, {1}, "s");
    f.Commit();
  }
  h5::File f = h5::File::OpenReadOnly(path_);
  try {
    ReadTrajectory(f.root().OpenGroup("leg_0"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no 'position' dataset"), std::string::npos) << e.what();
  }
}

// A stored flight's name is read back as its leg number: a damaged name ("leg_x", as another
// program could write) is bad input naming the file and the group, not std::stoi's bare
// std::invalid_argument (which the command would report as an internal error).
TEST_F(ResultsFileTest, AFlightWithADamagedNameIsBadInputNamingIt) {
  for (const std::string name : {"leg_x", "leg_", "leg_3x", "leg_99999999999"}) {
    fs::remove(path_);
    {
      h5::File f = h5::File::Create(path_);
      h5::Group root = f.root();
      WriteRun(root, FullRecord());
      h5::Group flights =
          root.OpenGroup("runs").OpenGroup("00112233aabbccdd").OpenGroup("trajectories");
      WriteTrajectory(flights, name, FullRecord().trajectories[0]);
      f.Commit();
    }
    h5::File f = h5::File::OpenReadOnly(path_);
    try {
      ReadRun(f.root().OpenGroup("runs").OpenGroup("00112233aabbccdd"));
      FAIL() << name;
    } catch (const BadInputError& e) {
      EXPECT_EQ(std::string(e.what()), path_ + ":/runs/00112233aabbccdd/trajectories/" + name +
                                           ": a stored flight's name is not leg_<number>");
    }
  }
}

}  // namespace
}  // namespace airpilot
