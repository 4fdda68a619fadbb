// RunWorker: an `airpilot worker` child (common/process.h) -> planned runs handed to it in turn
// (each run's resolved config written to the parts folder, a job on the worker's stdin) ->
// "progress PHASE DONE TOTAL" lines and, per run, its exit code. A run's stderr is its log. If
// the worker ends with a run in flight (a crash, a signal, or the Python learner that replaced
// it), its exit status is that run's.
#pragma once

#include <signal.h>

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/process.h"
#include "experiments/sweep/sweep.h"

namespace airpilot {

// The files of one run in the parts folder: <id>.toml, <id>.h5, <id>.log and the work folder.
struct RunFiles {
  RunFiles(const std::string& parts_dir, const std::string& id);
  std::string toml, part, log, work;
};

// The run id a part file holds, or "" if it is not a complete single-run file.
std::string PartRunId(const std::string& part);

class RunWorker {
 public:
  using OnStarted = std::function<void(const PlannedRun& run)>;
  using OnProgress =
      std::function<void(const PlannedRun& run, const std::string& phase, long done, long total)>;
  // A run the worker has ended: its files and status.
  struct Finished {
    const PlannedRun* run;
    RunFiles files;
    ProcessResult result;
  };
  // Runs handed over at once: the one in flight and the next, already in the worker's stdin, so
  // that it starts the moment the previous one ends instead of after a round trip to us.
  static constexpr size_t kDepth = 2;

  // Starts the worker; throws std::runtime_error when it cannot be started. learner "sb3": the
  // Python learner's worker (`airpilot worker --learner sb3`), for runs with that learner only.
  RunWorker(const std::string& binary, int threads, const std::string& videos_dir,
            const std::string& train_store, const std::string& learner = "");

  // The worker that takes `run`: "sb3" for a run trained by SB3, "" for every other.
  static std::string KindOf(const PlannedRun& run) { return run.learner == "sb3" ? "sb3" : ""; }
  const std::string& kind() const { return kind_; }
  // Whether it ever said "worker started": one that ended before that never ran a job.
  bool ever_started() const { return ever_started_; }
  // What the ended worker wrote on its own stderr (its errors, not a run's).
  std::string Describe() const { return ended_ ? ended_->Describe() : ""; }

  // Hands the worker a run after those it holds (fewer than kDepth, and alive); false if the
  // worker has gone.
  bool Queue(const PlannedRun& run, const std::string& parts_dir);
  size_t held() const { return jobs_.size(); }
  pid_t pid() const { return process_->pid(); }
  int stdout_fd() const { return process_->stdout_fd(); }
  int exit_fd() const { return process_->exit_fd(); }
  // Reads what the worker wrote (never blocks): the start of each run, and each complete progress
  // line with the run it belongs to (the running one).
  void ReadProgress(const OnStarted& on_started, const OnProgress& on_progress);
  // The next run that has ended, if any (never blocks). Once the worker itself has ended, the
  // run it had started gets its exit status, and those it never started come back from
  // TakeUnstarted.
  std::optional<Finished> TakeFinished();
  std::vector<const PlannedRun*> TakeUnstarted();
  // Whether the worker process has ended (reaped); an ended worker takes no more runs.
  bool ended() const { return ended_.has_value(); }
  // No more runs: the worker exits at the end of its stdin.
  void Close() { process_->CloseStdin(); }
  void Stop() { process_->Signal(SIGTERM); }  // asks for a clean stop (it keeps its checkpoint)

 private:
  struct Job {
    const PlannedRun* run;
    RunFiles files;
    bool started = false;     // the worker said "worker started"
    std::optional<int> code;  // ... and "worker finished CODE"
  };
  std::string kind_;
  bool ever_started_ = false;
  std::unique_ptr<Subprocess> process_;
  std::deque<Job> jobs_;  // handed over, in order; at most one started and not finished
  std::optional<ProcessResult> ended_;
  std::string pending_;  // a partial line
};

}  // namespace airpilot
