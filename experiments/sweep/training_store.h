// TrainingStore: a folder of trained-policy snapshots that the runs of a sweep share. A run's
// resolved config -> its training key (the config without what only uses the policy: [run],
// [evaluation], [render], and without the budget; with the model files' hashes) ->
// <root>/<key id>/<timesteps>.ckpt, one
// checkpoint per checkpoint_interval. A run with budget T resumes from the key's largest snapshot
// <= T (none left to train when it is T), so the policy controllers of one seed, its target modes
// and its budgets train once. PPO resumed from a checkpoint ends bitwise where the uninterrupted
// run ends (tests/experiments/sweep/training_store_test.cc), so results do not depend on the store.
// A snapshot that cannot be resumed from (damaged, cut short, empty, not a checkpoint, or another
// key's) is never used: it is moved to <root>/<key id>/damaged/ and the training redone from the
// furthest good one.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace airpilot {

// What a policy's training depends on: the config without [run], [evaluation] and [render], and
// without train.timesteps and train.checkpoint_interval.
std::string TrainingKeyText(const std::string& config_toml);
// train.timesteps of a resolved config (-1 if it holds none).
int64_t TrainingBudget(const std::string& config_toml);
// The key's id: StableId of TrainingKeyText and the run's inputs (RunInputs::Text(), the model
// files' hashes), so that a model edited between two runs of a key never continues the other's
// training.
std::string TrainingKeyId(const std::string& config_toml, const std::string& inputs_text);

class TrainingStore {
 public:
  // Creates <root>/<key id>/ (std::runtime_error naming the folder when it cannot).
  TrainingStore(const std::string& root, const std::string& config_toml,
                const std::string& inputs_text);
  ~TrainingStore();
  TrainingStore(const TrainingStore&) = delete;
  TrainingStore& operator=(const TrainingStore&) = delete;

  const std::string& dir() const { return dir_; }
  // Told of each snapshot set aside: a message naming the store file, why, and where it went.
  using OnDamaged = std::function<void(const std::string& message)>;
  // The good snapshot with the most timesteps <= budget, or "" when there is none; those it
  // meets on the way down that cannot be used are moved to the damaged folder, each told.
  std::string BestSnapshot(int64_t budget, const OnDamaged& on_damaged = {}) const;
  // Why the snapshot at `path` cannot be resumed from by a run of this key (its CRC-32 fails, it
  // is cut short, empty or not a checkpoint, or it was written for another training key), or ""
  // when it can.
  std::string SnapshotProblem(const std::string& path) const;
  // Where set-aside snapshots go: <dir>/damaged/, each under its name (numbered if taken).
  static constexpr const char* kDamagedFolder = "damaged";
  // Blocks until no other process trains this key (flock on <dir>/lock), until destruction: two
  // workers given runs of one key train it once, the second resuming from the first's snapshot.
  void Lock();

 private:
  // Moves `path` into the damaged folder; returns its new path.
  std::string SetAside(const std::string& path) const;
  // The snapshots of the key, by timesteps.
  std::vector<std::pair<int64_t, std::string>> Snapshots() const;

  std::string key_text_;
  std::string dir_;
  int lock_fd_ = -1;
};

}  // namespace airpilot
