// Sweep scheduler: a SweepPlan (or one shard of it) -> child `airpilot run` processes, J at a
// time, sharing the cores between them (each gets cores / J VecEnv threads) -> each finished run
// merged into the results file, which is only ever replaced whole (temporary name + rename), so
// a kill at any moment leaves every run committed so far readable. Failed runs are recorded and
// the rest go on; --resume skips runs already complete; a stop token (the command sets it on SIGINT
// / SIGTERM) stops it cleanly.
#pragma once

#include <spdlog/logger.h>

#include <deque>
#include <optional>
#include <string>
#include <utility>

#include "common/errors.h"
#include "common/stop_token.h"
#include "experiments/sweep/progress.h"
#include "experiments/sweep/sweep.h"

namespace airpilot {

struct SweepOptions {
  std::string out;  // the results file
  int jobs = 1;     // runs at a time
  int cores = 0;    // to share; 0 = the CPUs this process may use
  bool resume = false;
  std::optional<std::pair<int, int>> shard;  // (i, N): runs with index % N == i
  std::string airpilot_binary;               // the child command; empty = this executable
  std::string log_level = "info";            // passed to the children
  // The results file is rewritten (a copy of it plus the new runs) at most this often, and at
  // most every 20 x the cost of one rewrite, so that rewriting stays a small share of the time.
  double commit_interval_s = 2.0;
  // Once requested, no run starts and the running ones are stopped (to run again with --resume);
  // completed runs are committed. Null: only the runs' end ends the sweep. Must outlive the call.
  const StopToken* stop = nullptr;
};

struct SweepOutcome {
  int selected = 0;  // runs of this sweep (or shard)
  int skipped = 0;   // complete before this call (--resume)
  int complete = 0;  // complete now, skipped ones included
  int failed = 0;
  bool interrupted = false;
  // Why the results file could not be written (a full disk, say), or "" if it could: the sweep
  // then stopped scheduling; every completed run stays in the parts folder for --resume.
  std::string commit_error;
};

// The folder beside the output where runs are prepared: <out>.parts
std::string PartsFolder(const std::string& out);

// Throws BadInputError when the output exists without --resume, or holds another sweep.
SweepOutcome RunSweep(const SweepPlan& plan, const SweepOptions& options, SweepProgress& progress,
                      spdlog::logger& log);

// The runs to do, longest first, so that the long trainings start first and every core stays
// busy to the end: by an estimated cost (seconds on the reference machine, docs/performance.md):
// for the run that trains a training key (training_store.h: its first with the largest budget)
// its budget times its learner's time per step, for a tuned-pid run its gain search, for any
// other an evaluation. Stable (plan order among equals), the trainer of a key before the others
// of the key, which read its snapshots: results and run ids do not change.
void OrderLongestFirst(std::deque<const PlannedRun*>& queue);
double EstimatedRunCost(const PlannedRun& run, bool trains);

// The CPUs this process may run on (its affinity mask; Slurm's --cpus-per-task shows here).
int UsableCores();

}  // namespace airpilot
