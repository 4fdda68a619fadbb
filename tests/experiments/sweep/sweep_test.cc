// Sweep expansion: the cartesian product in file order with seeds innermost, bases and their
// overrides, stable ids, and config errors that name the file, line and column.
#include "experiments/sweep/sweep.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "common/errors.h"
#include "experiments/config/config_error.h"
#include "experiments/config/controllers.h"
#include "experiments/config/param_format.h"
#include "experiments/sweep/run_config.h"
#include "experiments/sweep/shard.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

class SweepTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // The message of the ConfigError PlanSweep throws.
  std::string ErrorOf(const std::string& path, const std::vector<std::string>& sets = {}) {
    try {
      PlanSweep(path, sets);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  }
  airpilot::testing::TempDir temp_{"sweep_test"};
  const fs::path& dir_ = temp_.path();
};

constexpr const char* kTwoAxes = R"([evaluation]
episodes = 3

[sweep]
name = "two"
seeds = 2

[sweep.axes]
"run.controller" = ["px4-default", "fixed-pid"]
"reward.variant" = ["paper", "dense", "energy"]
)";

TEST_F(SweepTest, CartesianProductInFileOrderWithSeedsInnermost) {
  const SweepPlan plan = PlanSweep(Write("s.toml", kTwoAxes), {});
  EXPECT_EQ(plan.name, "two");
  ASSERT_EQ(plan.runs.size(), 12u);
  ASSERT_EQ(plan.axes.size(), 2u);
  EXPECT_EQ(plan.axes[0].key, "run.controller");  // file order, not toml++'s key order
  const PlannedRun& r5 = plan.runs[5];
  EXPECT_EQ(r5.index, 5);
  EXPECT_EQ(r5.axes.at("run.controller"), "px4-default");
  EXPECT_EQ(r5.axes.at("reward.variant"), "energy");
  EXPECT_EQ(r5.seed, 1);
  EXPECT_EQ(plan.runs[6].axes.at("run.controller"), "fixed-pid");
  EXPECT_EQ(plan.runs[6].seed, 0);
  // Every run's config is resolved, with what it derives from [run].
  const RunConfig c = LoadResolvedRunConfig(r5.config_toml, "r5");
  EXPECT_EQ(c.env.reward.variant, "energy");
  EXPECT_EQ(c.evaluation.episodes, 3);
  EXPECT_EQ(c.ppo.seed, 1);
  EXPECT_EQ(c.env.vec_env.seed, 1);
  EXPECT_EQ(c.env.task.action_mode, "position");  // px4-default flies position setpoints
}

// Groups: the union of products, each inside the shared axes; the stored sweep config re-expands
// to the same runs; overlapping groups or an axis given twice are errors naming the place.
TEST_F(SweepTest, GroupsAreTheUnionOfTheirProductsInsideTheSharedAxes) {
  const std::string path = Write("g.toml", R"([evaluation]
episodes = 3

[sweep]
seeds = 2

[sweep.axes]
"evaluation.targets" = ["fixed", "random"]

[sweep.groups.policies]
"run.controller" = ["steady-state", "airpilot"]
"train.timesteps" = [2048, 4096, 8192]

[sweep.groups.fixed]
"run.controller" = ["px4-default"]
)");
  const SweepPlan plan = PlanSweep(path, {});
  // 2 targets x (2 x 3 + 1) x 2 seeds: group by group in file order, each group's product with
  // the shared axes outermost and seeds innermost.
  ASSERT_EQ(plan.runs.size(), 28u);
  ASSERT_EQ(plan.groups.size(), 2u);
  EXPECT_EQ(plan.groups[0].name, "policies");
  EXPECT_EQ(plan.runs[0].axes.at("evaluation.targets"), "fixed");
  EXPECT_EQ(plan.runs[0].controller, "steady-state");
  EXPECT_EQ(plan.runs[1].seed, 1);
  EXPECT_EQ(plan.runs[2].axes.at("train.timesteps"), "4096");
  EXPECT_EQ(plan.runs[11].controller, "airpilot");
  EXPECT_EQ(plan.runs[11].axes.at("train.timesteps"), "8192");
  EXPECT_EQ(plan.runs[12].axes.at("evaluation.targets"), "random");
  EXPECT_EQ(plan.runs[24].controller, "px4-default");
  EXPECT_EQ(plan.runs[24].axes.count("train.timesteps"), 0u);
  EXPECT_EQ(plan.runs[26].axes.at("evaluation.targets"), "random");
  const SweepPlan again = PlanSweep(Write("stored.toml", plan.config_toml), {});
  ASSERT_EQ(again.runs.size(), plan.runs.size());
  for (size_t i = 0; i < plan.runs.size(); ++i) EXPECT_EQ(again.runs[i].id, plan.runs[i].id);

  try {
    PlanSweep(Write("dup.toml", R"([sweep.axes]
"run.controller" = ["px4-default"]
[sweep.groups.a]
"run.controller" = ["fixed-pid"]
)"),
              {});
    FAIL() << "an axis both shared and in a group must be refused";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dup.toml:4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[sweep.groups.a]"), std::string::npos) << e.what();
  }
  try {
    PlanSweep(Write("overlap.toml", R"([sweep.groups.a]
"run.controller" = ["px4-default", "fixed-pid"]
[sweep.groups.b]
"run.controller" = ["fixed-pid"]
)"),
              {});
    FAIL() << "overlapping groups must be refused";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("repeats an earlier run"), std::string::npos) << e.what();
  }
}

// The shipped study configs expand and validate: every run resolved, and the study's shape.
TEST_F(SweepTest, TheReproductionStudyExpandsAndValidates) {
  const std::string dir = std::string(AIRPILOT_SOURCE_DIR) + "/experiments/configs/";
  const SweepPlan study = PlanSweep(dir + "reproduction.toml", {});
  // (2 policies x 2 learners x 4 budgets + 3 fixed) x 2 winds + 2 x 4 + 1 + 4, x 2 targets x 10.
  EXPECT_EQ(study.runs.size(), 1020u);
  std::map<std::string, int> per_controller;
  for (const PlannedRun& r : study.runs) ++per_controller[r.controller];
  EXPECT_EQ(per_controller["airpilot"], 2 * (2 * 4 * 2 + 4 + 4) * 10);
  EXPECT_EQ(per_controller["paper-pid"], 2 * 2 * 10);
  EXPECT_EQ(per_controller["tuned-pid"], (2 + 1) * 2 * 10);
  // Budgets largest first (SB3 trains once), and every budget a multiple of the snapshot interval.
  const RunConfig first = LoadResolvedRunConfig(study.runs.front().config_toml, "run 0");
  EXPECT_EQ(first.train.timesteps, 204800);
  for (const PlannedRun& r : study.runs) {
    if (!FindController(r.controller).needs_policy) continue;
    const RunConfig c = LoadResolvedRunConfig(r.config_toml, r.id);
    ASSERT_EQ(c.train.timesteps % c.train.checkpoint_interval, 0) << r.id;
  }
  EXPECT_EQ(PlanSweep(dir + "reproduction_quick.toml", {}).runs.size(), 66u);
  EXPECT_EQ(PlanSweep(dir + "rewards.toml", {}).runs.size(), 80u);
}

TEST_F(SweepTest, IdsAreStableAndFollowTheResolvedConfig) {
  const std::string path = Write("s.toml", kTwoAxes);
  const SweepPlan a = PlanSweep(path, {});
  const SweepPlan b = PlanSweep(path, {});
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].id, b.runs[i].id);
    EXPECT_EQ(a.runs[i].id, RunId(a.runs[i].config_toml, a.runs[i].inputs));
    EXPECT_EQ(a.runs[i].inputs.Text(), ReadRunInputs("models/airframes/clover4/scene.xml").Text());
    EXPECT_EQ(a.runs[i].id.size(), 16u);
  }
  EXPECT_EQ(a.id, b.id);
  // The same value spelled through --set gives the same run; another value another run and sweep.
  const SweepPlan same = PlanSweep(path, {"evaluation.episodes=3"});
  EXPECT_EQ(same.runs[0].id, a.runs[0].id);
  const SweepPlan other = PlanSweep(path, {"evaluation.episodes=4"});
  EXPECT_NE(other.runs[0].id, a.runs[0].id);
  EXPECT_NE(other.id, a.id);
  // Thread counts do not change results, but they are part of the config: the command line of
  // the children overrides them without touching the id (tested in the scheduler).
  std::set<std::string> ids;
  for (const PlannedRun& r : a.runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), a.runs.size());
}

// The airframe is a sweep axis like any key: each run flies its folder with that folder's [px4]
// as the cascade's defaults, a [cascade] key of the file winning over them; without such an axis
// the file's [cascade] keys stay as written.
TEST_F(SweepTest, TheAirframeIsASweepAxisEachRunWithItsPx4Defaults) {
  const fs::path source = fs::path(AIRPILOT_SOURCE_DIR) / "models/airframes/clover4";
  for (const char* name : {"a", "b"}) fs::copy(source, dir_ / name, fs::copy_options::recursive);
  std::ofstream(dir_ / "b" / "airframe.toml", std::ios::app)
      << "MC_ROLLRATE_P = 0.14\nMC_PITCHRATE_P = 0.13\n";
  const std::string path = Write("airframes.toml", R"([cascade]
MC_PITCHRATE_P = 0.2

[sweep]
name = "airframes"
seeds = 1

[sweep.axes]
"model.airframe_dir" = [")" + (dir_ / "a").string() + R"(", ")" +
                                                       (dir_ / "b").string() + R"("]
)");
  const SweepPlan plan = PlanSweep(path, {});
  ASSERT_EQ(plan.runs.size(), 2u);
  const RunConfig a = LoadResolvedRunConfig(plan.runs[0].config_toml, "run 0");
  const RunConfig b = LoadResolvedRunConfig(plan.runs[1].config_toml, "run 1");
  EXPECT_EQ(a.env.cascade.MC_ROLLRATE_P, 0.15);  // PX4's default: the Clover sets none
  EXPECT_EQ(b.env.cascade.MC_ROLLRATE_P, 0.14);  // b's [px4]
  EXPECT_EQ(a.env.cascade.MC_PITCHRATE_P, 0.2);  // the file's [cascade] over both
  EXPECT_EQ(b.env.cascade.MC_PITCHRATE_P, 0.2);
  EXPECT_NE(plan.runs[0].inputs.Text(), plan.runs[1].inputs.Text());  // b's airframe.toml
  EXPECT_NE(plan.runs[0].inputs.Text().find(" " + (dir_ / "a").string() + "/airframe.toml"),
            std::string::npos);
  // An unknown airframe on an axis: exit 2 listing the known ones.
  const std::string bad = Write("bad.toml", R"([sweep]
name = "bad"
[sweep.axes]
"model.airframe" = ["clover4", "x9000"]
)");
  const std::string e = ErrorOf(bad);
  EXPECT_NE(e.find("unknown airframe 'x9000'; known airframes: "), std::string::npos) << e;
  // No airframe axis: the base's [cascade] keys stay, its airframe's [px4] under them.
  const SweepPlan other = PlanSweep(Write("other.toml", R"([model]
airframe_dir = ")" + (dir_ / "b").string() + R"("
[cascade]
MC_ROLLRATE_P = 0.3
[sweep]
name = "other"
[sweep.axes]
"evaluation.episodes" = [1, 2]
)"),
                                    {});
  for (const PlannedRun& r : other.runs) {
    const RunConfig c = LoadResolvedRunConfig(r.config_toml, r.id);
    EXPECT_EQ(c.env.cascade.MC_ROLLRATE_P, 0.3);
    EXPECT_EQ(c.env.cascade.MC_PITCHRATE_P, 0.13);
  }
}

TEST_F(SweepTest, ABaseIsOverriddenKeyByKey) {
  Write("base.toml", kTwoAxes);
  const std::string path = Write("small.toml", R"(base = "base.toml"
[evaluation]
trajectories = 0

[sweep]
seeds = [4, 9]

[sweep.axes]
"reward.variant" = ["precision"]
)");
  const SweepPlan plan = PlanSweep(path, {});
  EXPECT_EQ(plan.name, "two");      // from the base
  ASSERT_EQ(plan.runs.size(), 4u);  // 2 controllers x 1 reward x 2 seeds
  EXPECT_EQ(plan.runs[1].seed, 9);
  const RunConfig c = LoadResolvedRunConfig(plan.runs[1].config_toml, "r1");
  EXPECT_EQ(c.evaluation.episodes, 3);      // the base's
  EXPECT_EQ(c.evaluation.trajectories, 0);  // the override's
  EXPECT_EQ(c.env.reward.variant, "precision");
  // The stored sweep config expands to the same runs on its own.
  const std::string resolved = Write("resolved.toml", plan.config_toml);
  const SweepPlan again = PlanSweep(resolved, {});
  ASSERT_EQ(again.runs.size(), plan.runs.size());
  for (size_t i = 0; i < plan.runs.size(); ++i) EXPECT_EQ(again.runs[i].id, plan.runs[i].id);
  EXPECT_EQ(again.id, plan.id);
}

TEST_F(SweepTest, ConfigErrorsNameTheLine) {
  EXPECT_NE(ErrorOf(Write("a.toml", "[evaluation]\nepisodez = 3\n")).find("a.toml:2:1"),
            std::string::npos);
  const std::string wrong_type = ErrorOf(Write("b.toml", "[evaluation]\n\nepisodes = \"three\"\n"));
  EXPECT_NE(wrong_type.find("b.toml:3:"), std::string::npos) << wrong_type;
  const std::string range = ErrorOf(Write("c.toml", "[evaluation]\nepisodes = -1\n"));
  EXPECT_NE(range.find("c.toml:2:"), std::string::npos) << range;
  // An axis value is reported where it is written.
  const std::string axis = ErrorOf(Write("d.toml", R"([sweep]
[sweep.axes]
"reward.variant" = ["paper",
  "fancy"]
)"));
  EXPECT_NE(axis.find("d.toml:4:3"), std::string::npos) << axis;
  EXPECT_NE(axis.find("reward.variant"), std::string::npos) << axis;
  // An axis value has its key's type, as in the file: a string is no number (it was taken as one).
  const std::string text =
      ErrorOf(Write("s.toml", "[sweep.axes]\n\"cascade.MPC_XY_P\" = [\"0.5\"]\n"));
  EXPECT_NE(text.find("s.toml:2:23"), std::string::npos) << text;
  EXPECT_NE(text.find("expected double (a number), got string \"0.5\""), std::string::npos) << text;
  const std::string key = ErrorOf(Write("e.toml", "[sweep.axes]\n\"reward.flavour\" = [1]\n"));
  EXPECT_NE(key.find("e.toml:2:"), std::string::npos) << key;
  EXPECT_NE(key.find("unknown key 'flavour'"), std::string::npos) << key;
  EXPECT_NE(ErrorOf(Write("f.toml", "[sweep]\nseeds = 0\n")).find("f.toml:2:9"), std::string::npos);
  EXPECT_NE(ErrorOf(Write("g.toml", "[sweep]\nseeds = [1, 1]\n")).find("appears twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("h.toml", "[sweep]\nsedes = 3\n")).find("h.toml:2:1"), std::string::npos);
  EXPECT_NE(ErrorOf(Write("i.toml", "[sweep.axes]\n\"run.seed\" = [1, 2]\n")).find("sweep.seeds"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("j.toml", "[sweep.axes]\n\"reward.variant\" = []\n")).find("non-empty"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("k.toml", "[sweep.axes]\n\"reward.variant\" = [\"paper\", \"paper\"]\n"))
                .find("repeats an earlier run"),
            std::string::npos);
  const std::string base = ErrorOf(Write("l.toml", "base = \"nowhere.toml\"\n"));
  EXPECT_NE(base.find("l.toml:1:"), std::string::npos) << base;
  Write("m.toml", "base = \"n.toml\"\n");
  EXPECT_NE(ErrorOf(Write("n.toml", "base = \"m.toml\"\n")).find("cycle"), std::string::npos);
  EXPECT_NE(ErrorOf(Write("o.toml", "[sweep.slurm]\ncpus_per_task = 0\n")).find("o.toml:2:"),
            std::string::npos);
}

// 3 axes of 10 values x 1000 seeds: 10^6 runs, counted from the sizes and refused before a
// single run is expanded (expanding them filled memory past 1 GB without finishing).
std::string MillionRuns(const std::string& sweep_keys) {
  std::string text = "[sweep]\nseeds = 1000\n" + sweep_keys + "[sweep.axes]\n";
  for (const char* key : {"cascade.MPC_XY_P", "cascade.MPC_Z_P", "cascade.MPC_XY_VEL_P_ACC"}) {
    text += fmt::format("\"{}\" = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]\n", key);
  }
  return text;
}

TEST_F(SweepTest, AMillionRunSweepIsRefusedWithItsCountBeforeExpanding) {
  const std::string path = Write("million.toml", MillionRuns(""));
  try {
    ReadSweep(path, {});
    FAIL() << "a sweep of 10^6 runs must be refused";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("million.toml"), std::string::npos) << what;
    EXPECT_NE(what.find("1000000 runs"), std::string::npos) << what;
    EXPECT_NE(what.find("sweep.max_runs = 100000"), std::string::npos) << what;
  }
  EXPECT_NE(ErrorOf(path).find("1000000 runs"), std::string::npos);  // PlanSweep as well
  // Raised, the limit lets it through, counted without expanding (that would take hours).
  const SweepPlan raised = ReadSweep(Write("raised.toml", MillionRuns("max_runs = 1000000\n")), {});
  EXPECT_EQ(raised.run_count, 1000000);
  EXPECT_TRUE(raised.runs.empty());
  EXPECT_NE(raised.config_toml.find("max_runs = 1000000"), std::string::npos);
}

// The count is the expansion's size, groups included, and max_runs is its inclusive bound.
TEST_F(SweepTest, MaxRunsBoundsTheCountedRuns) {
  const std::string twelve =
      std::string(kTwoAxes).insert(std::string(kTwoAxes).find("seeds"), "max_runs = 12\n");
  const SweepPlan plan = PlanSweep(Write("twelve.toml", twelve), {});
  EXPECT_EQ(plan.run_count, 12);
  EXPECT_EQ(plan.runs.size(), 12u);
  std::string eleven = twelve;
  eleven.replace(eleven.find("max_runs = 12"), 13, "max_runs = 11");
  const std::string refused = ErrorOf(Write("eleven.toml", eleven));
  EXPECT_NE(refused.find("12 runs, more than sweep.max_runs = 11"), std::string::npos) << refused;
  // Groups: 2 shared x (2 x 3 + 1) x 2 seeds = 28, the sum of the groups' products.
  const std::string groups = ErrorOf(Write("g.toml", R"([sweep]
seeds = 2
max_runs = 27
[sweep.axes]
"evaluation.targets" = ["fixed", "random"]
[sweep.groups.policies]
"run.controller" = ["steady-state", "airpilot"]
"train.timesteps" = [2048, 4096, 8192]
[sweep.groups.fixed]
"run.controller" = ["px4-default"]
)"));
  EXPECT_NE(groups.find("28 runs, more than sweep.max_runs = 27"), std::string::npos) << groups;
  // A count past int64 saturates and is still refused: 19 axes of 10 values.
  std::string huge = "[sweep.axes]\n";
  for (int i = 0; i < 19; ++i)
    huge += fmt::format("\"cascade.K{}\" = [{}]\n", i, "0,1,2,3,4,5,6,7,8,9");
  EXPECT_NE(ErrorOf(Write("huge.toml", huge)).find("more than 9223372036854775807 runs"),
            std::string::npos);
  // The limit itself is validated where it is written.
  const std::string zero = ErrorOf(Write("zero.toml", "[sweep]\nmax_runs = 0\n"));
  EXPECT_NE(zero.find("zero.toml:2:12"), std::string::npos) << zero;
  EXPECT_NE(zero.find("sweep.max_runs: value 0 is out of range [1, 2147483647]"), std::string::npos)
      << zero;
  EXPECT_NE(ErrorOf(Write("text.toml", "[sweep]\nmax_runs = \"many\"\n")).find("text.toml:2:12"),
            std::string::npos);
}

// ExpandSweep hands each run over before expanding the next: `--list` prints as it goes and a
// caller that keeps none holds one run at a time. A bad value stops it where it is written.
TEST_F(SweepTest, RunsAreExpandedOneAtATime) {
  const std::string path = Write("stream.toml", R"([sweep]
[sweep.axes]
"reward.variant" = ["paper", "dense",
  "fancy"]
)");
  const SweepPlan plan = ReadSweep(path, {});
  EXPECT_EQ(plan.run_count, 3);
  std::vector<int> seen;
  try {
    ExpandSweep(plan, {}, [&](PlannedRun&& r) { seen.push_back(r.index); });
    FAIL() << "the third run is invalid";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stream.toml:4:3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(seen, (std::vector<int>{0, 1}));
  // The streamed sweep id is the planned one.
  const std::string good = Write("good.toml", kTwoAxes);
  std::vector<std::string> ids;
  const std::string id =
      ExpandSweep(ReadSweep(good, {}), {}, [&](PlannedRun&& r) { ids.push_back(r.id); });
  const SweepPlan planned = PlanSweep(good, {});
  EXPECT_EQ(id, planned.id);
  ASSERT_EQ(ids.size(), planned.runs.size());
  for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], planned.runs[i].id);
}

// The stored sweep config (the results file's sweep_config_toml) goes through the config's TOML
// writer: string axis values that look like numbers, quotes, backslashes, unicode, newlines and
// spaces stay the strings they were, so the stored table parses and re-expands to the same runs
// (issue 29: "3d" and 1.14 were written bare, a"b unescaped).
TEST_F(SweepTest, TheStoredSweepTableReExpandsToTheSameRuns) {
  Write("odd_base.toml", R"([evaluation]
episodes = 2
[sweep.groups."a b"]
"reward.variant" = ["paper"]
)");
  const std::string path = Write("odd_values.toml", R"(base = "odd_base.toml"
[sweep]
name = "odd \"name\" \\ é"
seeds = [3, 1]
[sweep.axes]
"render.ffmpeg" = ["3d", "1.14", "a\"b", "back\\slash", "ünïcödé ✈", "new\nline", " spaced ",
                   "\"quoted\"", 'lit\eral', "tab\tx"]
evaluation.target = [[5, 5, 1.5], [4.0, 4.5, 2.0]]
[sweep.groups.c]
"reward.variant" = ["dense"]
)");
  const std::vector<std::string> ffmpeg = {"3d",        "1.14",      "a\"b",     "back\\slash",
                                           "ünïcödé ✈", "new\nline", " spaced ", "\"quoted\"",
                                           "lit\\eral", "tab\tx"};
  const std::vector<std::string> sets = {"evaluation.trajectories=1"};
  const SweepPlan plan = PlanSweep(path, sets);
  ASSERT_EQ(plan.runs.size(), 2u * ffmpeg.size() * 2 * 2);  // 2 groups x 10 x 2 targets x 2 seeds
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    const PlannedRun& r = plan.runs[i];
    const RunConfig c = LoadResolvedRunConfig(r.config_toml, r.id);
    EXPECT_EQ(c.render.video.ffmpeg, ffmpeg[(i / 4) % ffmpeg.size()]) << i;
    EXPECT_EQ(r.axes.at("render.ffmpeg"), c.render.video.ffmpeg);  // the axes/ attribute: itself
    EXPECT_EQ(c.evaluation.trajectories, 1);
  }
  // Saved as a file, the stored config is the same sweep: its name, runs, ids and sweep id.
  const SweepPlan again = PlanSweep(Write("stored.toml", plan.config_toml), {});
  EXPECT_EQ(again.name, "odd \"name\" \\ é");
  ASSERT_EQ(again.runs.size(), plan.runs.size());
  for (size_t i = 0; i < plan.runs.size(); ++i) EXPECT_EQ(again.runs[i].id, plan.runs[i].id) << i;
  EXPECT_EQ(again.id, plan.id);
  EXPECT_EQ(again.config_toml, plan.config_toml);  // and stores itself unchanged
}

// Each run is its resolved base (the file and the sets, loaded once per sweep) with its axes:
// the same config, to the byte, as loading the file with the sets, the axes and the seed as
// `--set`s, which the expansion did per run (and so parsed the whole file, every axis value in
// it, once per run).
TEST_F(SweepTest, ARunIsTheFileWithTheSetsAndItsAxes) {
  Write("chain_base.toml", std::string(kTwoAxes) + "[cascade]\nMPC_XY_P = 0.9\n");
  const std::string path = Write("chain.toml", R"(base = "chain_base.toml"
[evaluation]
trajectories = 1
[sweep.axes]
"evaluation.targets" = ["fixed", "random"]
"render.ffmpeg" = [" x\"y ", "z"]
)");
  const std::vector<std::string> sets = {"cascade.MPC_Z_P=0.8", "render.camera=free"};
  const SweepPlan plan = PlanSweep(path, sets);
  ASSERT_EQ(plan.runs.size(), 2u * 3 * 2 * 2 * 2);
  for (const PlannedRun& r : plan.runs) {
    std::vector<std::string> run_sets = sets;
    for (const auto& [key, value] : r.axes) {
      if (key == "run.seed") continue;
      const bool text = key == "render.ffmpeg";
      run_sets.push_back(key + "=" + (text ? config::QuoteTomlString(value) : value));
    }
    run_sets.push_back(fmt::format("run.seed={}", r.seed));
    std::string toml;
    LoadRunConfig(path, run_sets, nullptr, toml);
    EXPECT_EQ(toml, r.config_toml) << r.index;
  }
}

// Expansion is linear in an axis's length: the heap allocations per run are the same for an axis
// of 1,000 values and one of 2,000 (counted, not timed). It parsed the whole file per run, so
// they grew with the axis: a 100,000-value axis listed 12 runs/s.
TEST_F(SweepTest, ExpansionIsLinearInAnAxissLength) {
  auto per_run = [this](int values) {
    std::string axis;
    for (int i = 0; i < values; ++i) axis += fmt::format("{}{}", i ? ", " : "", 0.5 + i * 1e-5);
    const std::string path =
        Write(fmt::format("long{}.toml", values),
              "[sweep]\n[sweep.axes]\n\"cascade.MPC_XY_P\" = [" + axis + "]\n");
    const SweepPlan plan = ReadSweep(path, {});
    int runs = 0;
    airpilot::testing::AllocationCounter counter;
    ExpandSweep(plan, {}, [&runs](PlannedRun&&) { ++runs; });
    EXPECT_EQ(runs, values);
    return static_cast<double>(counter.count()) / values;
  };
  const double short_axis = per_run(1000), long_axis = per_run(2000);
  EXPECT_GT(short_axis, 0);
  EXPECT_LT(long_axis, 1.02 * short_axis)
      << short_axis << " allocations per run, then " << long_axis;
}

// A file with no [sweep] table, in itself or a base, is no sweep: refused naming the file (it ran
// one default run before), after the config's own errors (ConfigErrorsNameTheLine).
TEST_F(SweepTest, AFileWithoutASweepTableIsRefused) {
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"empty.toml", ""}, {"plain.toml", "[evaluation]\nepisodes = 3\n"}}) {
    const std::string path = Write(name, text);
    const std::string what = ErrorOf(path);
    EXPECT_NE(what.find(path + ": no [sweep] table"), std::string::npos) << what;
    EXPECT_NE(what.find("airpilot run FILE"), std::string::npos) << what;
    EXPECT_THROW(ReadSweep(path, {}), config::ConfigError);  // --list reads it so
  }
  // A base's [sweep] table makes a sweep of the file that bases on it.
  Write("base.toml", kTwoAxes);
  const SweepPlan plan = PlanSweep(Write("on_base.toml", "base = \"base.toml\"\n"), {});
  EXPECT_EQ(plan.name, "two");
  EXPECT_EQ(plan.runs.size(), 12u);
}

// sweep.name goes into file names and the Slurm script: empty, '/' and control characters are
// refused at the key's line; other characters survive the stored sweep config.
TEST_F(SweepTest, SweepNamesThatCannotNameAFileAreRefused) {
  int k = 0;
  for (const char* value : {R"("")", R"("a/b")", R"("a\nb")", R"("a\tb")", R"("a\u007fb")"}) {
    const std::string file = fmt::format("name{}.toml", k++);
    const std::string what = ErrorOf(Write(file, fmt::format("\n[sweep]\nname = {}\n", value)));
    EXPECT_NE(what.find(file + ":3:8: sweep.name: must be a non-empty name"), std::string::npos)
        << value << ": " << what;
  }
  const SweepPlan odd = PlanSweep(Write("odd.toml", "[sweep]\nname = 'it\"s a \\ $(x)'\n"), {});
  EXPECT_EQ(odd.name, "it\"s a \\ $(x)");
  EXPECT_EQ(PlanSweep(Write("odd_stored.toml", odd.config_toml), {}).name, odd.name);
  // Without a name the file's stem names the sweep.
  EXPECT_EQ(PlanSweep(Write("stem.toml", "[sweep]\nseeds = 1\n"), {}).name, "stem");
}

// A [sweep.slurm] text goes into an #SBATCH line: a newline there would start a shell line.
TEST_F(SweepTest, SlurmTextsWithControlCharactersAreRefused) {
  for (const char* key : {"time", "mem", "partition", "account"}) {
    const std::string file = fmt::format("slurm_{}.toml", key);
    const std::string what =
        ErrorOf(Write(file, fmt::format("[sweep.slurm]\n{} = \"x\\nrm -rf y\"\n", key)));
    EXPECT_NE(what.find(fmt::format("{}:2:", file)), std::string::npos) << what;
    EXPECT_NE(what.find(fmt::format("sweep.slurm.{}: must not hold a newline", key)),
              std::string::npos)
        << what;
  }
  const SweepPlan fine = ReadSweep(Write("fine.toml", "[sweep.slurm]\ntime = \"00:05:00\"\n"), {});
  EXPECT_EQ(fine.slurm.time, "00:05:00");
}

// [sweep] and [sweep.slurm] are read through the config schema: each key's type and range, an
// unknown key or table with "did you mean" (a typo of a table the sweep reads itself included),
// every problem at its file:line:column, all of them in one message.
TEST_F(SweepTest, SweepKeysAreCheckedByTheSchema) {
  const std::string typo = ErrorOf(Write("t.toml", "[sweep]\nseds = 3\n"));
  EXPECT_NE(typo.find("t.toml:2:1: unknown key 'seds' in [sweep]; did you mean 'seeds'?"),
            std::string::npos)
      << typo;
  const std::string table =
      ErrorOf(Write("a.toml", "[sweep.axis]\n\"reward.variant\" = [\"paper\"]\n"));
  EXPECT_NE(table.find("a.toml:1:8: unknown table [sweep.axis]; did you mean [sweep.axes]?"),
            std::string::npos)
      << table;
  const std::string slurm = ErrorOf(Write("s.toml", "[sweep.slurm]\ncpu_per_task = 4\n"));
  EXPECT_NE(slurm.find("s.toml:2:1: unknown key 'cpu_per_task' in [sweep.slurm]; did you mean "
                       "'cpus_per_task'?"),
            std::string::npos)
      << slurm;
  const std::string both = ErrorOf(
      Write("b.toml", "[sweep]\nname = 3\nseeds = \"x\"\n[sweep.slurm]\ncpus_per_task = 1.5\n"));
  EXPECT_NE(both.find("b.toml:2:8: sweep.name: expected string, got integer 3"), std::string::npos)
      << both;
  EXPECT_NE(both.find("b.toml:3:9: sweep.seeds: must be a count"), std::string::npos) << both;
  EXPECT_NE(both.find("b.toml:5:17: sweep.slurm.cpus_per_task: expected int (an integer), got "
                      "float 1.5"),
            std::string::npos)
      << both;
  const std::string axis =
      ErrorOf(Write("x.toml", "[sweep.axes]\n\"reward.variant\" = \"paper\"\n"));
  EXPECT_NE(axis.find("x.toml:2:20: sweep.axes: axis 'reward.variant' must be a non-empty array "
                      "of values, got string \"paper\""),
            std::string::npos)
      << axis;
  const std::string group = ErrorOf(Write("g.toml", "[sweep.groups]\na = 1\n"));
  EXPECT_NE(group.find("g.toml:2:5: sweep.groups.a: must be a table of axes [sweep.groups.a]"),
            std::string::npos)
      << group;
  const std::string big = ErrorOf(Write("m.toml", "[sweep.slurm]\nmax_parallel = 1000001\n"));
  EXPECT_NE(big.find("m.toml:2:16: sweep.slurm.max_parallel: value 1000001 is out of range "
                     "[0, 1000000]"),
            std::string::npos)
      << big;
  // What the schema reads lands in the plan, a base's keys overridden by the file's.
  Write("slurm_base.toml", "[sweep.slurm]\ncpus_per_task = 8\nmem = \"16G\"\n[sweep]\nseeds = 3\n");
  const SweepPlan plan = ReadSweep(
      Write("slurm.toml", "base = \"slurm_base.toml\"\n[sweep.slurm]\nmem = \"32G\"\n"), {});
  EXPECT_EQ(plan.slurm.cpus_per_task, 8);
  EXPECT_EQ(plan.slurm.mem, "32G");
  EXPECT_EQ(plan.seeds, (std::vector<int>{0, 1, 2}));
}

TEST_F(SweepTest, ShardArguments) {
  EXPECT_EQ(ParseShard("0/4"), std::make_pair(0, 4));
  EXPECT_EQ(ParseShard("3/4"), std::make_pair(3, 4));
  EXPECT_THROW(ParseShard("4/4"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard("-1/4"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard("1/0"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard("1/4x"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard("1"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard(""), airpilot::BadInputError);
  EXPECT_THROW(ParseShard("/4"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard("1/"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard(" 1/4"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard("+1/4"), airpilot::BadInputError);
  EXPECT_THROW(ParseShard("1/2/3"), airpilot::BadInputError);
  // The full range of N, and nothing past it wraps around into it.
  EXPECT_EQ(ParseShard("2147483646/2147483647"), std::make_pair(2147483646, 2147483647));
  EXPECT_EQ(ParseShard("0/1"), std::make_pair(0, 1));
  for (const char* wraps : {"1/4294967298", "0/99999999999", "4294967296/4294967297",
                            "0/2147483648", "0/18446744073709551617", "1/-4294967295"}) {
    try {
      ParseShard(wraps);
      ADD_FAILURE() << wraps << " was accepted";
    } catch (const airpilot::BadInputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("--shard '") + wraps + "'"), std::string::npos) << what;
      EXPECT_NE(what.find("2147483647"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace airpilot

namespace airpilot {
namespace {

// train.task is an axis like any key: each run's resolved config holds its task, and a name the
// env registry lacks is reported where the axis writes it, with the known names.
TEST_F(SweepTest, TheTaskIsASweepAxis) {
  const SweepPlan plan = PlanSweep(Write("t.toml", R"([sweep.axes]
"train.task" = ["goto", "pendulum"]
)"),
                                   {});
  ASSERT_EQ(plan.runs.size(), 2u);
  EXPECT_EQ(LoadResolvedRunConfig(plan.runs[0].config_toml, "r0").env_entry().name, "goto");
  EXPECT_EQ(LoadResolvedRunConfig(plan.runs[1].config_toml, "r1").env_entry().name, "pendulum");
  const std::string bad = ErrorOf(Write("u.toml", R"([sweep.axes]
"train.task" = ["goto",
  "trak"]
)"));
  EXPECT_NE(bad.find("u.toml:3:3"), std::string::npos) << bad;
  EXPECT_NE(bad.find("unknown task \"trak\"; known: goto, pendulum"), std::string::npos) << bad;
}

}  // namespace
}  // namespace airpilot
