// The training store: which configs share a training, and that a run resumed from another run's
// snapshot is the run that trains alone, bit for bit.
#include "experiments/sweep/training_store.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/atomic_file.h"
#include "experiments/sweep/run_config.h"
#include "experiments/sweep/run_executor.h"
#include "experiments/sweep/sweep.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  RunConfig config;
  std::string toml;
};

Loaded Load(std::vector<std::string> sets) {
  // A small PPO: 512-step rollouts, snapshots every 1024 steps.
  for (const char* s :
       {"ppo.n_steps=512", "ppo.batch_size=128", "ppo.n_epochs=2", "vec_env.num_envs=1",
        "train.checkpoint_interval=1024", "train.eval_interval=1024", "train.eval_episodes=2",
        "evaluation.episodes=2", "evaluation.trajectories=0"}) {
    sets.insert(sets.begin(), s);
  }
  Loaded l;
  l.config = LoadRunConfig("", sets, nullptr, l.toml);
  return l;
}

std::string InputsOf(const Loaded& l) { return ReadRunInputs(l.config.env.model.path).Text(); }

class TrainingStoreTest : public ::testing::Test {
 protected:
  RunRecord Run(const Loaded& l, const std::string& work, bool store) {
    RunOptions o;
    o.work_dir = (dir_ / work).string();
    if (store) o.train_store = (dir_ / "store").string();
    updates_ = 0;
    o.on_progress = [this](const RunProgress& p) { updates_ += p.phase == "train" && p.done > 0; };
    return ExecuteRun(l.config, l.toml, o);
  }
  airpilot::testing::TempDir temp_{"training_store_test"};
  const fs::path& dir_ = temp_.path();
  int updates_ = 0;  // PPO updates the last Run() made
};

TEST_F(TrainingStoreTest, KeyIgnoresWhatOnlyUsesThePolicyAndTheBudget) {
  const std::string airpilot = TrainingKeyText(Load({"run.controller=airpilot"}).toml);
  EXPECT_EQ(airpilot, TrainingKeyText(Load({"run.controller=steady-state"}).toml));
  EXPECT_EQ(airpilot, TrainingKeyText(Load({"evaluation.targets=fixed"}).toml));
  EXPECT_EQ(airpilot, TrainingKeyText(Load({"train.timesteps=4096"}).toml));
  EXPECT_NE(airpilot, TrainingKeyText(Load({"run.seed=1"}).toml));
  EXPECT_NE(airpilot, TrainingKeyText(Load({"train.learner=sb3"}).toml));
  EXPECT_NE(airpilot, TrainingKeyText(Load({"train.eval_interval=2048"}).toml));
  EXPECT_NE(airpilot, TrainingKeyText(Load({"run.controller=pure-drl"}).toml));  // velocity mode
  EXPECT_NE(airpilot, TrainingKeyText(Load({"reward.variant=dense"}).toml));
  EXPECT_EQ(TrainingBudget(Load({"train.timesteps=4096"}).toml), 4096);
}

// steady-state after airpilot at one budget trains nothing; a larger budget resumes from the
// snapshot; both equal the runs that train alone.
TEST_F(TrainingStoreTest, ARunFromASnapshotEqualsTheRunTrainedAlone) {
  const Loaded first = Load({"train.timesteps=2048", "run.controller=airpilot"});
  const RunRecord a = Run(first, "a", true);
  const TrainingStore store((dir_ / "store").string(), first.toml, InputsOf(first));
  EXPECT_TRUE(fs::exists(store.BestSnapshot(2048)));
  EXPECT_EQ(fs::path(store.BestSnapshot(2048)).filename(), "2048.ckpt");
  EXPECT_EQ(fs::path(store.BestSnapshot(1500)).filename(), "1024.ckpt");
  EXPECT_EQ(store.BestSnapshot(500), "");

  const Loaded steady = Load({"train.timesteps=2048", "run.controller=steady-state"});
  const RunRecord shared = Run(steady, "b", true);
  EXPECT_EQ(updates_, 0);  // trained by the airpilot run already
  const RunRecord alone = Run(steady, "c", false);
  EXPECT_EQ(updates_, 4);
  ASSERT_TRUE(shared.training && alone.training && a.training);
  EXPECT_EQ(shared.training->updates.size(), alone.training->updates.size());
  EXPECT_EQ(shared.training->updates.back().policy_loss,
            alone.training->updates.back().policy_loss);
  EXPECT_EQ(shared.training->updates.back().policy_loss, a.training->updates.back().policy_loss);
  EXPECT_EQ(shared.evaluation.summary.effective_speed_mps,
            alone.evaluation.summary.effective_speed_mps);
  EXPECT_EQ(shared.evaluation.summary.nav_error_m, alone.evaluation.summary.nav_error_m);

  const Loaded longer = Load({"train.timesteps=4096", "run.controller=airpilot"});
  const RunRecord resumed = Run(longer, "d", true);
  EXPECT_EQ(updates_, 4);  // 2048 -> 4096 only
  const RunRecord fresh = Run(longer, "e", false);
  ASSERT_TRUE(resumed.training && fresh.training);
  ASSERT_EQ(resumed.training->updates.size(), fresh.training->updates.size());
  ASSERT_EQ(resumed.training->evaluations.size(), fresh.training->evaluations.size());
  for (size_t k = 0; k < fresh.training->updates.size(); ++k) {
    EXPECT_EQ(resumed.training->updates[k].approx_kl, fresh.training->updates[k].approx_kl) << k;
  }
  EXPECT_EQ(resumed.training->episodes.size(), fresh.training->episodes.size());
  EXPECT_EQ(resumed.evaluation.summary.effective_speed_mps,
            fresh.evaluation.summary.effective_speed_mps);
  EXPECT_EQ(resumed.evaluation.summary.mean_return, fresh.evaluation.summary.mean_return);
  EXPECT_EQ(fs::path(store.BestSnapshot(1 << 20)).filename(), "4096.ckpt");
}

// A snapshot that fails its checksum, or is another key's, is never resumed from: BestSnapshot
// moves it to damaged/ (named in the message) and goes on to the furthest good one.
TEST_F(TrainingStoreTest, ADamagedOrForeignSnapshotIsSetAsideForTheNextGoodOne) {
  const Loaded first = Load({"train.timesteps=2048", "run.controller=airpilot"});
  Run(first, "a", true);
  const TrainingStore store((dir_ / "store").string(), first.toml, InputsOf(first));
  const std::string s2048 = store.BestSnapshot(2048);
  const std::string s1024 = store.BestSnapshot(1500);
  std::string bytes = ReadFileBytes(s2048);
  bytes[bytes.size() / 2] ^= 0x01;
  WriteFileAtomically(s2048, bytes);
  EXPECT_NE(store.SnapshotProblem(s2048).find("CRC-32"), std::string::npos);
  std::vector<std::string> told;
  const auto tell = [&](const std::string& m) { told.push_back(m); };
  EXPECT_EQ(store.BestSnapshot(4096, tell), s1024);
  ASSERT_EQ(told.size(), 1u);
  EXPECT_NE(told[0].find(s2048), std::string::npos) << told[0];
  EXPECT_FALSE(fs::exists(s2048));
  EXPECT_EQ(ReadFileBytes((fs::path(store.dir()) / "damaged" / "2048.ckpt").string()), bytes);

  // Another seed's snapshot under this key's name: foreign, though its checksum is good.
  const Loaded other = Load({"train.timesteps=1024", "run.controller=airpilot", "run.seed=5"});
  Run(other, "b", true);
  const TrainingStore other_store((dir_ / "store").string(), other.toml, InputsOf(other));
  WriteFileAtomically(s1024, ReadFileBytes(other_store.BestSnapshot(1024)));
  EXPECT_NE(store.SnapshotProblem(s1024).find("another training"), std::string::npos);
  EXPECT_EQ(store.BestSnapshot(4096, tell), "");
  EXPECT_EQ(told.size(), 2u);
  EXPECT_TRUE(fs::exists(fs::path(store.dir()) / "damaged" / "1024.ckpt"));
  EXPECT_EQ(other_store.SnapshotProblem(other_store.BestSnapshot(1024)), "");
}

}  // namespace
}  // namespace airpilot
