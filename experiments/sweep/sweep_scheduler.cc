#include "experiments/sweep/sweep_scheduler.h"

#include <fmt/format.h>
#include <poll.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "common/errors.h"
#include "experiments/config/controllers.h"
#include "experiments/hdf5/h5.h"
#include "experiments/results/results_file.h"
#include "experiments/sweep/results_commit.h"
#include "experiments/sweep/run_worker.h"
#include "experiments/sweep/training_store.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

std::string TailOf(const std::string& path, size_t max_lines) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    lines.push_back(line);
    if (lines.size() > max_lines) lines.pop_front();
  }
  std::string text;
  for (const std::string& l : lines) text += (text.empty() ? "" : "\n") + l;
  return text;
}

std::string ExitText(const ProcessResult& r) {
  if (r.signal != 0) return fmt::format("killed by signal {} ({})", r.signal, strsignal(r.signal));
  return fmt::format("exit code {}", r.exit_code);
}

ResultsHeader HeaderOf(const SweepPlan& plan, const SweepOptions& o) {
  ResultsHeader h;
  h.sweep_id = plan.id;
  h.sweep_name = plan.name;
  h.sweep_config_toml = plan.config_toml;
  h.software_version = SoftwareVersion();
  h.git_commit = GitCommit();
  h.shard = o.shard ? fmt::format("{}/{}", o.shard->first, o.shard->second) : "";
  h.runs_planned = static_cast<int64_t>(plan.runs.size());
  return h;
}

RunRecord FailedRecord(const PlannedRun& run, const std::string& error) {
  RunRecord r;
  r.id = run.id;
  r.index = run.index;
  r.status = RunStatus::kFailed;
  r.error = error;
  r.controller = run.controller;
  r.seed = run.seed;
  r.axes = run.axes;
  r.config_toml = run.config_toml;
  r.inputs = run.inputs.Text();
  return r;
}

}  // namespace

double EstimatedRunCost(const PlannedRun& run, bool trains) {
  // Seconds per run on the reference machine (docs/performance.md, reproduction.toml's runs'
  // wall_s on 2 cores): only their order matters.
  constexpr double kSb3PerStep = 3.0e-4;  // 1,226 s for 20 SB3 trainings of 204,800 steps
  constexpr double kPpoPerStep = 6.3e-5;  // 516 s for 40 of ours
  constexpr double kTunedPid = 4.3;       // 258 s for 60 gain searches
  constexpr double kEvaluation = 0.36;    // 320 s for the 880 other runs
  if (!run.learner.empty() && trains) {
    return static_cast<double>(std::max<int64_t>(TrainingBudget(run.config_toml), 0)) *
           (run.learner == "sb3" ? kSb3PerStep : kPpoPerStep);
  }
  if (FindController(run.controller).build == ControllerBuild::kTunedPid) return kTunedPid;
  return kEvaluation;
}

void OrderLongestFirst(std::deque<const PlannedRun*>& queue) {
  // The run that trains a key is its first with the largest budget; the others of the key read
  // its snapshots (training_store.h) and cost an evaluation.
  std::map<std::string, const PlannedRun*> trainer;
  for (const PlannedRun* r : queue) {
    if (r->learner.empty()) continue;
    const PlannedRun*& t = trainer[TrainingKeyId(r->config_toml, r->inputs.Text())];
    if (!t || TrainingBudget(r->config_toml) > TrainingBudget(t->config_toml)) t = r;
  }
  std::set<const PlannedRun*> trains;
  for (const auto& [key, r] : trainer) trains.insert(r);
  std::map<const PlannedRun*, double> cost;
  for (const PlannedRun* r : queue) cost[r] = EstimatedRunCost(*r, trains.count(r) > 0);
  std::stable_sort(queue.begin(), queue.end(), [&](const PlannedRun* a, const PlannedRun* b) {
    return cost.at(a) > cost.at(b);
  });
}

namespace {

// One call of RunSweep, as named stages: CheckOutput -> FindFinishedRuns -> RunChildren ->
// Finish. It owns the workers (one still running when it is destroyed is killed).
class SweepExecution {
 public:
  SweepExecution(const SweepPlan& plan, const SweepOptions& o, SweepProgress& progress,
                 spdlog::logger& log)
      : plan_(plan),
        o_(o),
        progress_(progress),
        log_(log),
        header_(HeaderOf(plan, o)),
        parts_dir_(PartsFolder(o.out)) {
    for (const PlannedRun& r : plan.runs) {
      if (!o.shard || r.index % o.shard->second == o.shard->first) selected_.push_back(&r);
    }
    outcome_.selected = static_cast<int>(selected_.size());
  }

  // Refuses an output that exists without --resume, is unreadable, or holds another sweep, or
  // whose runs (or finished parts) read a model file that has changed since (naming the file);
  // collects the runs that are complete in it.
  void CheckOutput();
  // --resume: what earlier calls finished (complete in the file, or as part files) is not run
  // again; the rest is queued longest first (OrderLongestFirst).
  void FindFinishedRuns();
  // Runs the queue J children at a time until it is empty or a stop was requested, committing
  // finished runs as it goes.
  void RunChildren();
  // The last commit; the parts folder goes once every run is complete.
  SweepOutcome Finish();

 private:
  // The training store's snapshots that the runs to do would resume from and that cannot be
  // used (damaged, foreign): moved aside and named in the log before any run starts, so that
  // their trainings are redone from the furthest good snapshot instead of failing every resume.
  void SetAsideDamagedSnapshots();
  // Before the parts folder goes: its set-aside snapshots move to <out>.damaged/<key>/.
  void KeepDamagedSnapshots();
  bool StopRequested() const { return o_.stop && o_.stop->requested(); }
  std::string StoreRoot() const { return (fs::path(parts_dir_) / "train").string(); }
  // BadInputError naming the file when a run in `root` read another version of a file
  // the planned runs read (by name: RunInput::name).
  void CheckInputsUnchanged(const h5::Group& root, const std::string& source);
  // Hands queued runs of the worker's kind (RunWorker::KindOf) to it, in queue order, until it
  // holds RunWorker::kDepth.
  void Feed(RunWorker& worker);
  // Whether a queued run is of that kind of worker.
  bool Queued(const std::string& kind) const;
  void FinishRun(const PlannedRun& run, const RunFiles& files, const ProcessResult& result);
  void ReadProgress();
  void ReapFinished();
  void Commit();
  void CommitWhenDue();
  // Commit() (the last one also makes an empty sweep's file), recording a failure in
  // outcome_.commit_error.
  void TryCommit(bool last = false);

  const SweepPlan& plan_;
  const SweepOptions& o_;
  SweepProgress& progress_;
  spdlog::logger& log_;
  const ResultsHeader header_;
  const std::string parts_dir_;
  std::vector<const PlannedRun*> selected_;
  std::set<std::string> complete_;
  std::map<std::string, const RunInput*> current_inputs_;  // name -> the file as it is now
  std::deque<const PlannedRun*> queue_;
  std::vector<FinishedPart> to_commit_;
  std::vector<RunRecord> failed_to_commit_;
  // Each takes runs in turn (one process start per worker, not per run); gone once ended.
  std::vector<std::unique_ptr<RunWorker>> workers_;
  int held_ = 0;  // runs handed to workers and not yet ended
  std::string binary_;
  int threads_ = 1;
  std::chrono::steady_clock::time_point last_commit_ = std::chrono::steady_clock::now();
  double commit_cost_s_ = 0.0;
  SweepOutcome outcome_;
};

void SweepExecution::CheckInputsUnchanged(const h5::Group& root, const std::string& source) {
  if (current_inputs_.empty()) {
    for (const PlannedRun& r : plan_.runs) {
      for (const RunInput& input : r.inputs.files) current_inputs_.emplace(input.name, &input);
    }
  }
  if (!root.Has("runs")) return;
  const h5::Group runs = root.OpenGroup("runs");
  for (const std::string& id : runs.Children()) {
    const h5::Group g = runs.OpenGroup(id);
    if (!g.Has("inputs")) continue;
    for (const auto& [name, hash] : ParseInputsText(g.ReadString("inputs"))) {
      const auto it = current_inputs_.find(name);
      if (it == current_inputs_.end() || it->second->hash == hash) continue;
      throw BadInputError(fmt::format(
          "{} changed since run {} in {} was flown with it (its hash was {}, now {}; {} as the "
          "config names it): resuming would mix runs of two models; put the file back as it "
          "was, or sweep into another --out",
          it->second->path, id, source, hash, it->second->hash, name));
    }
  }
}

void SweepExecution::CheckOutput() {
  if ((fs::exists(o_.out) || fs::exists(parts_dir_)) && !o_.resume) {
    throw BadInputError(fmt::format(
        "{} exists (or its {} folder): pass --resume to continue that sweep, or choose another "
        "--out (nothing was overwritten)",
        o_.out, fs::path(parts_dir_).filename().string()));
  }
  // Runs finished in the parts folder and not yet committed: flown with today's files?
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(parts_dir_, ec)) {
    if (e.path().extension() != ".h5" || PartRunId(e.path().string()).empty()) continue;
    h5::File part = h5::File::OpenReadOnly(e.path().string());
    CheckInputsUnchanged(part.root(), e.path().string());
  }
  if (!fs::exists(o_.out)) return;
  // A file that is no results file of ours (foreign, damaged, empty, a folder) is refused here
  // with the words every command uses for it (BadInputError: exit 2).
  h5::File f = h5::File::OpenReadOnly(o_.out);
  const h5::Group root = f.root();
  const ResultsHeader existing = ReadHeader(root);
  // Before the sweep id, which then differs too: this names the file.
  CheckInputsUnchanged(root, o_.out);
  if (existing.sweep_id != header_.sweep_id || existing.shard != header_.shard) {
    throw BadInputError(fmt::format(
        "{} holds another sweep (id {}, shard '{}'; this one is {}, shard '{}'): its runs or "
        "config differ; choose another --out",
        o_.out, existing.sweep_id, existing.shard, header_.sweep_id, header_.shard));
  }
  const h5::Group runs = root.OpenGroup("runs");
  for (const std::string& id : runs.Children()) {
    if (ReadRunStatus(runs.OpenGroup(id)) == RunStatus::kComplete) complete_.insert(id);
  }
}

void SweepExecution::FindFinishedRuns() {
  fs::create_directories(parts_dir_);
  SetAsideDamagedSnapshots();
  for (const PlannedRun* r : selected_) {
    if (complete_.count(r->id)) {
      ++outcome_.skipped;
      continue;
    }
    const RunFiles files(parts_dir_, r->id);
    if (fs::exists(files.part) && PartRunId(files.part) == r->id) {
      to_commit_.push_back({r, files.part});  // finished by an earlier, interrupted call
      ++outcome_.skipped;
      continue;
    }
    queue_.push_back(r);
  }
  OrderLongestFirst(queue_);
  outcome_.complete = outcome_.skipped;
  if (outcome_.skipped) {
    log_.info("resuming: {} of {} runs already complete", outcome_.skipped, selected_.size());
  }
}

void SweepExecution::SetAsideDamagedSnapshots() {
  if (!fs::is_directory(StoreRoot())) return;  // nothing trained yet
  // Each run to do checks the snapshot it would start from (and those it passes on the way down),
  // as its child will: one read per key and budget, not one of every snapshot.
  std::set<std::pair<std::string, int64_t>> checked;
  for (const PlannedRun* r : selected_) {
    if (complete_.count(r->id) || !FindController(r->controller).needs_policy) continue;
    const TrainingStore store(StoreRoot(), r->config_toml, r->inputs.Text());
    const int64_t budget = TrainingBudget(r->config_toml);
    if (!checked.insert({store.dir(), budget}).second) continue;
    store.BestSnapshot(budget, [&](const std::string& message) { log_.warn("{}", message); });
  }
}

void SweepExecution::KeepDamagedSnapshots() {
  std::error_code ec;
  for (const fs::directory_entry& key : fs::directory_iterator(StoreRoot(), ec)) {
    const fs::path damaged = key.path() / TrainingStore::kDamagedFolder;
    if (!fs::is_directory(damaged)) continue;
    const fs::path keep = fs::path(o_.out + ".damaged");
    fs::create_directories(keep, ec);
    fs::path target = keep / key.path().filename();
    for (int n = 1; fs::exists(target); ++n) {
      target = keep / (key.path().filename().string() + "." + std::to_string(n));
    }
    fs::rename(damaged, target, ec);
    if (ec) {
      log_.error("cannot keep the set-aside snapshots of {} in {} ({}): they go with {}",
                 damaged.string(), target.string(), ec.message(), parts_dir_);
    } else {
      log_.warn("the training store snapshots that could not be used are kept in {}",
                target.string());
    }
  }
}

void SweepExecution::Feed(RunWorker& worker) {
  auto next = queue_.begin();
  while (worker.held() < RunWorker::kDepth) {
    next = std::find_if(next, queue_.end(), [&](const PlannedRun* r) {
      return RunWorker::KindOf(*r) == worker.kind();
    });
    if (next == queue_.end()) return;
    if (!worker.Queue(**next, parts_dir_)) return;  // the worker has gone: reaped below
    next = queue_.erase(next);
    ++held_;
  }
}

bool SweepExecution::Queued(const std::string& kind) const {
  return std::any_of(queue_.begin(), queue_.end(),
                     [&](const PlannedRun* r) { return RunWorker::KindOf(*r) == kind; });
}

void SweepExecution::FinishRun(const PlannedRun& run, const RunFiles& files,
                               const ProcessResult& result) {
  const bool ok = result.ok() && PartRunId(files.part) == run.id;
  progress_.Clear();
  if (ok) {
    to_commit_.push_back({&run, files.part});
    ++outcome_.complete;
    std::error_code ec;
    fs::remove(files.toml, ec);
    fs::remove_all(files.work, ec);
    log_.info("run {} ({}, seed {}) complete", run.id, run.controller, run.seed);
  } else if (StopRequested()) {
    log_.warn("run {} stopped by the interruption; it will run again with --resume", run.id);
  } else {
    const std::string written = result.ok() ? PartRunId(files.part) : "";
    const std::string why = !result.ok() ? ExitText(result)
                            : written.empty()
                                ? "it wrote no complete results file"
                                : fmt::format(
                                      "a model file it reads changed while the sweep ran (it "
                                      "flew as run {}, not as the planned {})",
                                      written, run.id);
    const std::string tail = TailOf(files.log, 5);
    failed_to_commit_.push_back(FailedRecord(run, tail.empty() ? why : why + ": " + tail));
    ++outcome_.failed;
    log_.error("run {} ({}, seed {}) failed ({}); its log: {}", run.id, run.controller, run.seed,
               why, files.log);
  }
  progress_.RunEnded(run.id, ok);
}

void SweepExecution::ReadProgress() {
  for (auto& worker : workers_) {
    worker->ReadProgress(
        [&](const PlannedRun& run) {
          progress_.RunStarted(
              run.id,
              fmt::format(
                  "{} {}", run.id.substr(0, 8),
                  run.controller + (plan_.seeds.size() > 1 ? fmt::format(" s{}", run.seed) : "")));
          log_.debug("run {} (index {}) started", run.id, run.index);
        },
        [&](const PlannedRun& run, const std::string& phase, long done, long total) {
          progress_.RunProgress(run.id, phase, done, total);
        });
  }
}

void SweepExecution::ReapFinished() {
  for (auto& worker : workers_) {
    while (const std::optional<RunWorker::Finished> done = worker->TakeFinished()) {
      --held_;
      FinishRun(*done->run, done->files, done->result);
    }
    // Handed over but never started (the worker ended first): back to the front of the queue.
    std::vector<const PlannedRun*> unstarted = worker->TakeUnstarted();
    held_ -= static_cast<int>(unstarted.size());
    if (!unstarted.empty() && !worker->ever_started() && !StopRequested()) {
      // A worker that ended before its first run would end so again: that run fails with its
      // words, instead of a new worker being started for it forever.
      const PlannedRun& run = *unstarted.front();
      unstarted.erase(unstarted.begin());
      progress_.Clear();
      const std::string why = "its worker ended before starting it: " + worker->Describe();
      failed_to_commit_.push_back(FailedRecord(run, why));
      ++outcome_.failed;
      log_.error("run {} ({}, seed {}) failed ({})", run.id, run.controller, run.seed, why);
      progress_.RunEnded(run.id, false);
    }
    queue_.insert(queue_.begin(), unstarted.begin(), unstarted.end());
  }
  for (auto it = workers_.begin(); it != workers_.end();) {
    if ((*it)->ended() && (*it)->held() == 0) {
      it = workers_.erase(it);
    } else {
      ++it;
    }
  }
}

void SweepExecution::Commit() {
  if (to_commit_.empty() && failed_to_commit_.empty()) return;
  const auto t0 = std::chrono::steady_clock::now();
  CommitRuns(o_.out, header_, to_commit_, failed_to_commit_);
  for (const FinishedPart& done : to_commit_) {
    const RunFiles files(parts_dir_, done.run->id);
    std::error_code ec;
    fs::remove(files.part, ec);
    fs::remove(files.log, ec);
  }
  to_commit_.clear();
  failed_to_commit_.clear();
  last_commit_ = std::chrono::steady_clock::now();
  commit_cost_s_ = std::chrono::duration<double>(last_commit_ - t0).count();
}

void SweepExecution::CommitWhenDue() {
  // Replacing the file costs a copy of it: commit at most every 20 x that cost.
  const double since =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_commit_).count();
  if (since >= std::max(o_.commit_interval_s, 20 * commit_cost_s_)) TryCommit();
}

void SweepExecution::TryCommit(bool last) {
  try {
    Commit();
    if (last && !fs::exists(o_.out)) CommitRuns(o_.out, header_, {}, {});  // even an empty sweep
  } catch (const std::exception& e) {
    // The old results file stands (h5::File::Commit) and the finished parts stay where they
    // are: nothing is lost, but nothing more is scheduled onto a disk that cannot take it.
    outcome_.commit_error = e.what();
  }
}

void SweepExecution::RunChildren() {
  const int cores = o_.cores > 0 ? o_.cores : UsableCores();
  const int jobs =
      std::max(1, std::min(o_.jobs, static_cast<int>(std::max<size_t>(queue_.size(), 1))));
  threads_ = std::max(1, cores / jobs);
  binary_ =
      o_.airpilot_binary.empty() ? fs::read_symlink("/proc/self/exe").string() : o_.airpilot_binary;
  log_.info("sweep '{}' ({}): {} runs to do, {} at a time, {} VecEnv thread(s) each; output {}",
            plan_.name, plan_.id, queue_.size(), jobs, threads_, o_.out);

  bool stopping = false;
  while (held_ > 0 || (!queue_.empty() && !stopping)) {
    if ((StopRequested() || !outcome_.commit_error.empty()) && !stopping) {
      stopping = true;
      progress_.Clear();
      const int signal = StopRequested() ? o_.stop->signal() : 0;
      log_.warn("{}: stopping; completed runs are kept", signal ? strsignal(signal)
                                                         : StopRequested()
                                                             ? "stop requested"
                                                             : "cannot write the results file");
      for (auto& worker : workers_) worker->Stop();
    }
    if (!stopping) {
      for (auto& worker : workers_) {
        if (!worker->ended()) Feed(*worker);
      }
      while (!queue_.empty() && static_cast<int>(workers_.size()) < jobs) {
        // The runs' shared training store lives with the parts: it goes when they go. Its kind
        // is the next run's: an SB3 run's worker is Python's, kept for the SB3 runs after it.
        const std::string kind = RunWorker::KindOf(*queue_.front());
        workers_.push_back(std::make_unique<RunWorker>(binary_, threads_, o_.out + ".videos",
                                                       (fs::path(parts_dir_) / "train").string(),
                                                       kind));
        log_.debug("worker {} ({}) started", workers_.back()->pid(), kind.empty() ? "C++" : kind);
        Feed(*workers_.back());
      }
    }
    // Workers with nothing left of their kind to do exit at the end of their input (making room
    // for a worker of the other kind).
    for (auto& worker : workers_) {
      if (stopping || !Queued(worker->kind())) worker->Close();
    }
    // Wake on progress output or an exit (pidfd), else every 100 ms for the progress bar.
    std::vector<pollfd> fds;
    for (auto& worker : workers_) {
      if (worker->stdout_fd() >= 0) fds.push_back({worker->stdout_fd(), POLLIN, 0});
      if (worker->exit_fd() >= 0) fds.push_back({worker->exit_fd(), POLLIN, 0});
    }
    poll(fds.data(), fds.size(), 100);
    ReadProgress();
    ReapFinished();
    CommitWhenDue();
    progress_.Draw();
  }
  outcome_.interrupted = StopRequested() || !queue_.empty();
}

SweepOutcome SweepExecution::Finish() {
  if (outcome_.commit_error.empty()) TryCommit(/*last=*/true);
  progress_.Clear();
  if (!outcome_.commit_error.empty()) {
    outcome_.interrupted = true;
    return outcome_;  // the parts folder keeps what the results file could not take
  }
  if (!outcome_.interrupted && outcome_.failed == 0) {
    KeepDamagedSnapshots();
    std::error_code ec;
    fs::remove_all(parts_dir_, ec);
  }
  return outcome_;
}

}  // namespace

std::string PartsFolder(const std::string& out) { return out + ".parts"; }

int UsableCores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
}

SweepOutcome RunSweep(const SweepPlan& plan, const SweepOptions& o, SweepProgress& progress,
                      spdlog::logger& log) {
  SweepExecution sweep(plan, o, progress, log);
  sweep.CheckOutput();
  sweep.FindFinishedRuns();
  sweep.RunChildren();
  SweepOutcome outcome = sweep.Finish();
  outcome.interrupted = outcome.interrupted || (o.stop && o.stop->requested());
  return outcome;
}

}  // namespace airpilot
