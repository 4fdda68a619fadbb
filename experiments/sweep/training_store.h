// TrainingStore: a folder of trained-policy snapshots that the runs of a sweep share. A run's
// resolved config -> its training key (the config without what only uses the policy: [run],
// [evaluation], [render], and without the budget) -> <root>/<key id>/<timesteps>.ckpt, one
// checkpoint per checkpoint_interval. A run with budget T resumes from the key's largest snapshot
// <= T (none left to train when it is T), so the policy controllers of one seed, its target modes
// and its budgets train once. PPO resumed from a checkpoint ends bitwise where the uninterrupted
// run ends (tests/experiments/sweep/training_store_test.cc), so results do not depend on the store.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace airpilot {

// What a policy's training depends on: the config without [run], [evaluation] and [render], and
// without train.timesteps and train.checkpoint_interval.
std::string TrainingKeyText(const std::string& config_toml);

class TrainingStore {
 public:
  // Creates <root>/<key id>/ (std::runtime_error naming the folder when it cannot).
  TrainingStore(const std::string& root, const std::string& config_toml);
  ~TrainingStore();
  TrainingStore(const TrainingStore&) = delete;
  TrainingStore& operator=(const TrainingStore&) = delete;

  const std::string& dir() const { return dir_; }
  // The snapshot with the most timesteps <= budget, or "" when there is none.
  std::string BestSnapshot(int64_t budget) const;
  // Blocks until no other process trains this key (flock on <dir>/lock), until destruction: two
  // workers given runs of one key train it once, the second resuming from the first's snapshot.
  void Lock();

 private:
  std::string dir_;
  int lock_fd_ = -1;
};

}  // namespace airpilot
