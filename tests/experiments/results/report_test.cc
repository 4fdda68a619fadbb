// The report on a hand-made results file: groups by swept key, means and 95 % CIs over seeds,
// and the paper's comparisons as percentages.
#include "experiments/results/report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/errors.h"
#include "experiments/results/results_file.h"

namespace airpilot {
namespace {

RunRecord MakeRun(int index, const std::string& controller, int seed, double speed, double nav) {
  RunRecord r;
  r.id = "run" + std::to_string(index);
  r.index = index;
  r.status = RunStatus::kComplete;
  r.controller = controller;
  r.seed = seed;
  r.axes = {{"run.controller", controller}, {"run.seed", std::to_string(seed)}};
  r.config_toml = "x";
  r.evaluation.summary.effective_speed_mps = speed;
  r.evaluation.summary.nav_error_m = nav;
  r.evaluation.summary.settling_time_s = 10.0 / speed;
  r.evaluation.summary.overshoot_m = 0.1;
  return r;
}

TEST(ReportTest, GroupsMeansIntervalsAndComparisons) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("report_test_" + std::to_string(::getpid()) + ".h5"))
                               .string();
  ResultsHeader h;
  h.sweep_id = "s";
  h.sweep_name = "hand-made";
  h.runs_planned = 7;
  std::vector<RunRecord> runs = {
      MakeRun(0, "px4-default", 0, 0.9, 1.0),  MakeRun(1, "px4-default", 1, 1.1, 2.0),
      MakeRun(2, "airpilot", 0, 1.0, 0.1),     MakeRun(3, "airpilot", 1, 1.4, 0.2),
      MakeRun(4, "steady-state", 0, 1.0, 0.3), MakeRun(5, "steady-state", 1, 1.0, 0.3),
  };
  RunRecord failed = MakeRun(6, "airpilot", 2, 0, 0);
  failed.status = RunStatus::kFailed;
  runs.push_back(failed);
  WriteResultsFileAtomically(path, h, runs);
  const Report r = BuildReport(path);
  std::filesystem::remove(path);

  EXPECT_EQ(r.runs_complete, 6);
  EXPECT_EQ(r.runs_failed, 1);
  EXPECT_EQ(r.key_names, std::vector<std::string>{"run.controller"});  // the seed is no group key
  ASSERT_EQ(r.groups.size(), 3u);
  EXPECT_EQ(r.groups[1].keys.at("run.controller"), "airpilot");
  const stats::MeanCi* speed = r.groups[1].Find("effective_speed_mps");
  ASSERT_NE(speed, nullptr);
  EXPECT_EQ(speed->n, 2);
  EXPECT_DOUBLE_EQ(speed->mean, 1.2);
  // sd = 0.2 sqrt(2); half-width = t(0.975, 1) sd / sqrt(2) = 12.7062 x 0.2
  EXPECT_NEAR(speed->ci95, 12.7062 * 0.2, 1e-3);

  auto find = [&](const std::string& metric, const std::string& versus) -> const Comparison* {
    for (const Comparison& c : r.comparisons) {
      if (c.metric == metric && c.versus == versus) return &c;
    }
    return nullptr;
  };
  const Comparison* nav = find("nav_error_m", "px4-default");
  ASSERT_NE(nav, nullptr);
  EXPECT_NEAR(nav->change_pct, 100.0 * (0.15 - 1.5) / 1.5, 1e-9);  // -90 %, the paper's figure
  EXPECT_EQ(nav->paper_pct, -90.0);
  const Comparison* fast = find("effective_speed_mps", "steady-state");
  ASSERT_NE(fast, nullptr);
  EXPECT_NEAR(fast->change_pct, 20.0, 1e-9);
  EXPECT_EQ(fast->paper_pct, 21.0);
  EXPECT_EQ(find("effective_speed_mps", "tuned-pid"), nullptr);  // no tuned-pid group here

  const std::string md = ReportMarkdown(r);
  EXPECT_NE(md.find("| airpilot | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("1.200 ± 2.541"), std::string::npos) << md;
  EXPECT_NE(md.find("-90.0 %"), std::string::npos) << md;
  const std::string csv = ReportCsv(r);
  EXPECT_NE(csv.find("run.controller,metric,mean,ci95,n\n"), std::string::npos);
  EXPECT_NE(csv.find("airpilot,effective_speed_mps,1.2,"), std::string::npos) << csv;
  const std::string json = ReportJson(r);
  EXPECT_NE(json.find("\"effective_speed_mps\":{\"mean\":1.2,\"ci95\":2.54"), std::string::npos)
      << json;
}

TEST(ReportTest, SeveralFilesArePooledTheirRunsGroupedTogether) {
  const std::string base =
      (std::filesystem::temp_directory_path() / ("report_test_pool_" + std::to_string(::getpid())))
          .string();
  ResultsHeader h;
  h.sweep_id = "a";
  h.sweep_name = "simulated";
  h.runs_planned = 2;
  WriteResultsFileAtomically(
      base + "_a.h5", h,
      {MakeRun(0, "paper-pid", 0, 1.0, 0.1), MakeRun(1, "paper-pid", 1, 1.2, 0.1)});
  h.sweep_id = "b";
  h.sweep_name = "flown";
  h.runs_planned = 1;
  RunRecord flight = MakeRun(0, "paper-pid", 0, 0.5, 0.3);
  flight.id = "flight";
  flight.axes["source"] = "\"mavlink\"";
  WriteResultsFileAtomically(base + "_b.h5", h, {flight});
  const Report r = BuildReport(std::vector<std::string>{base + "_a.h5", base + "_b.h5"});
  std::filesystem::remove(base + "_a.h5");
  std::filesystem::remove(base + "_b.h5");
  EXPECT_EQ(r.runs_complete, 3);
  EXPECT_EQ(r.runs_planned, 3);
  EXPECT_EQ(r.sweep_name, "simulated + flown");
  EXPECT_EQ(r.key_names, (std::vector<std::string>{"run.controller", "source"}));
  ASSERT_EQ(r.groups.size(), 2u);  // the simulations, and the flight apart
  EXPECT_EQ(r.groups[0].keys.at("source"), "");
  EXPECT_DOUBLE_EQ(r.groups[0].Find("effective_speed_mps")->mean, 1.1);
  EXPECT_EQ(r.groups[1].keys.at("source"), "\"mavlink\"");
  EXPECT_DOUBLE_EQ(r.groups[1].Find("effective_speed_mps")->mean, 0.5);
}

TEST(ReportTest, BadInput) {
  EXPECT_THROW(BuildReport("/nonexistent/results.h5"), airpilot::BadInputError);
}

}  // namespace
}  // namespace airpilot
