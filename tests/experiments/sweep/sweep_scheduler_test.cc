// The scheduler stops on its own stop token: no signal handler, no process-wide flag, so a second
// sweep in the same process starts clean and the process's signal dispositions are left alone.
#include "experiments/sweep/sweep_scheduler.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <spdlog/sinks/null_sink.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/stop_token.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

// Four runs without training, one episode each: short, and more than one to stop between.
constexpr const char* kSweep = R"([evaluation]
episodes = 1
trajectories = 0

[sweep]
name = "stoppable"
seeds = 4

[sweep.axes]
"run.controller" = ["px4-default"]
)";

class SweepSchedulerTest : public ::testing::Test {
 protected:
  SweepOutcome Sweep(const SweepPlan& plan, const StopToken* stop, bool resume) {
    SweepOptions o;
    o.out = out_;
    o.resume = resume;
    o.jobs = 1;
    o.cores = 1;
    o.commit_interval_s = 0;
    o.airpilot_binary = std::string(AIRPILOT_BINARY_DIR) + "/bin/airpilot";
    o.stop = stop;
    SweepProgress progress(stderr, false, static_cast<int>(plan.runs.size()), 0);
    spdlog::logger log("sweep", std::make_shared<spdlog::sinks::null_sink_mt>());
    return RunSweep(plan, o, progress, log);
  }

  airpilot::testing::TempDir temp_{"sweep_scheduler_test"};
  const std::string file_ = (temp_.path() / "stoppable.toml").string();
  const std::string out_ = (temp_.path() / "r.h5").string();
};

struct sigaction Disposition(int signal) {
  struct sigaction now {};
  sigaction(signal, nullptr, &now);
  return now;
}

TEST_F(SweepSchedulerTest, StopsOnItsTokenAndASecondCallStartsClean) {
  std::ofstream(file_) << kSweep;
  const SweepPlan plan = PlanSweep(file_, {});
  ASSERT_EQ(plan.runs.size(), 4u);
  const auto int_before = Disposition(SIGINT).sa_handler;
  const auto term_before = Disposition(SIGTERM).sa_handler;

  // A token requested before the call: no run starts, an empty results file, interrupted.
  StopToken stopped;
  stopped.Request();
  SweepOutcome r = Sweep(plan, &stopped, false);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.complete, 0);
  EXPECT_EQ(r.failed, 0);
  EXPECT_TRUE(fs::exists(out_));

  // Requested from another thread once the first run is committed (the file is replaced on each
  // commit; commit_interval 0 commits as soon as a run ends): the sweep stops with that run kept.
  StopToken mid;
  fs::remove(out_);
  fs::remove_all(PartsFolder(out_));
  std::thread stopper([&] {
    const fs::path parts = PartsFolder(out_);
    // The parts folder goes at the end of a sweep that completes: stop before that, or give up.
    while (!mid.requested()) {
      std::error_code ec;
      bool part_done = false;
      for (const auto& e : fs::directory_iterator(parts, ec)) {
        part_done = part_done || e.path().extension() == ".h5";
      }
      if (part_done || fs::exists(out_)) mid.Request(SIGINT);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  r = Sweep(plan, &mid, false);
  stopper.join();
  EXPECT_TRUE(r.interrupted);
  EXPECT_LT(r.complete, 4);
  EXPECT_EQ(r.failed, 0);
  EXPECT_TRUE(fs::exists(PartsFolder(out_)));  // kept for --resume

  // A fresh token: the stop of the calls before does not carry over; the rest runs.
  StopToken fresh;
  r = Sweep(plan, &fresh, true);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.complete, 4);
  EXPECT_EQ(r.failed, 0);
  EXPECT_FALSE(fs::exists(PartsFolder(out_)));
  // And no token at all: nothing to stop it.
  fs::remove(out_);
  r = Sweep(plan, nullptr, false);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.complete, 4);

  // The library installed no signal handler.
  EXPECT_EQ(Disposition(SIGINT).sa_handler, int_before);
  EXPECT_EQ(Disposition(SIGTERM).sa_handler, term_before);
}

// A planned run of a minimal resolved config: its training key is the learner and ppo.seed.
PlannedRun Planned(int index, const std::string& controller, const std::string& learner,
                   int64_t timesteps, int seed) {
  PlannedRun r;
  r.index = index;
  r.id = "run" + std::to_string(index);
  r.controller = controller;
  r.learner = learner;
  r.config_toml = "[run]\ncontroller = \"" + controller + "\"\n\n[train]\nlearner = \"" +
                  (learner.empty() ? "ppo" : learner) +
                  "\"\ntimesteps = " + std::to_string(timesteps) +
                  "\n\n[ppo]\nseed = " + std::to_string(seed) + "\n";
  return r;
}

std::vector<int> Indices(const std::deque<const PlannedRun*>& queue) {
  std::vector<int> indices;
  for (const PlannedRun* r : queue) indices.push_back(r->index);
  return indices;
}

TEST(OrderLongestFirstTest, TrainingsFirstSb3BeforeOursThenGainSearchesThenPlanOrder) {
  const std::vector<PlannedRun> runs = {
      Planned(0, "px4-default", "", 0, 0),
      Planned(1, "airpilot", "ppo", 20480, 0),       // reads run 2's snapshot
      Planned(2, "steady-state", "ppo", 204800, 0),  // trains key (ppo, 0)
      Planned(3, "airpilot", "sb3", 102400, 0),      // reads run 5's snapshot
      Planned(4, "tuned-pid", "", 0, 0),
      Planned(5, "airpilot", "sb3", 204800, 0),  // trains key (sb3, 0)
      Planned(6, "airpilot", "ppo", 204800, 1),  // trains key (ppo, 1)
      Planned(7, "airpilot", "ppo", 204800, 0),  // a second largest of (ppo, 0): reads
  };
  std::deque<const PlannedRun*> queue;
  for (const PlannedRun& r : runs) queue.push_back(&r);
  OrderLongestFirst(queue);
  EXPECT_EQ(Indices(queue), (std::vector<int>{5, 2, 6, 4, 0, 1, 3, 7}));
  // The costs behind it: an SB3 training is longer than ours of the same budget, a gain search
  // longer than an evaluation, and a run reading a snapshot costs an evaluation.
  EXPECT_GT(EstimatedRunCost(runs[5], true), EstimatedRunCost(runs[2], true));
  EXPECT_GT(EstimatedRunCost(runs[2], true), EstimatedRunCost(runs[4], false));
  EXPECT_GT(EstimatedRunCost(runs[4], false), EstimatedRunCost(runs[1], false));
  EXPECT_EQ(EstimatedRunCost(runs[1], false), EstimatedRunCost(runs[0], false));
}

TEST(OrderLongestFirstTest, ARunsLearnerIsSetOnlyWhenItsControllerTrains) {
  airpilot::testing::TempDir temp("order_longest_first");
  const std::string file = (temp.path() / "learners.toml").string();
  std::ofstream(file) << "[sweep]\nname = \"l\"\nseeds = 1\n\n[sweep.groups.p]\n"
                         "\"run.controller\" = [\"airpilot\"]\n\"train.learner\" = [\"ppo\", "
                         "\"sb3\"]\n\n[sweep.groups.f]\n\"run.controller\" = [\"px4-default\"]\n";
  const SweepPlan plan = PlanSweep(file, {});
  ASSERT_EQ(plan.runs.size(), 3u);
  EXPECT_EQ(plan.runs[0].learner, "ppo");
  EXPECT_EQ(plan.runs[1].learner, "sb3");
  EXPECT_EQ(plan.runs[2].learner, "");
}

}  // namespace
}  // namespace airpilot
