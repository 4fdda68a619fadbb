#include "experiments/sweep/sweep_scheduler.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "experiments/hdf5/h5.h"
#include "experiments/results/results_file.h"

extern char** environ;

namespace airpilot {
namespace {

namespace fs = std::filesystem;

// Set by SIGINT / SIGTERM; the loop polls it. The one piece of process-wide state, as signals are.
std::atomic<int> g_stop_signal{0};

void OnStopSignal(int signal) { g_stop_signal = signal; }

class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

struct Child {
  const PlannedRun* run = nullptr;
  pid_t pid = -1;
  int stdout_fd = -1;
  int exit_fd = -1;     // a pidfd: readable when the child has exited (-1 where unsupported)
  std::string pending;  // a partial progress line
  std::string part, log, toml, work;
};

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

std::string ExitText(int status) {
  if (WIFEXITED(status)) return fmt::format("exit code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return "ended abnormally";
}

// The run id a part file holds, or "" if it is not a complete single-run file.
std::string PartRunId(const std::string& part) {
  if (!h5::IsReadableHdf5(part)) return "";
  try {
    h5::File f = h5::File::OpenReadOnly(part);
    const std::vector<std::string> ids = RunIds(f.root());
    return ids.size() == 1 ? ids[0] : "";
  } catch (const std::exception&) {
    return "";
  }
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
  r.status = "failed";
  r.error = error;
  r.controller = run.controller;
  r.seed = run.seed;
  r.axes = run.axes;
  r.config_toml = run.config_toml;
  return r;
}

// Replaces the results file by a copy of itself plus the new runs (temporary name + rename).
void Commit(const std::string& out, const ResultsHeader& header,
            const std::vector<std::pair<const PlannedRun*, std::string>>& parts,
            const std::vector<RunRecord>& failed) {
  const std::string tmp = fmt::format("{}.tmp.{}", out, getpid());
  try {
    if (fs::exists(out)) {
      fs::copy_file(out, tmp, fs::copy_options::overwrite_existing);
    } else {
      h5::File f = h5::File::Create(tmp);
      h5::Group root = f.root();
      WriteHeader(root, header);
    }
    {
      h5::File f = h5::File::OpenReadWrite(tmp);
      h5::Group root = f.root();
      h5::Group runs = root.OpenGroup("runs");
      for (const auto& [run, part] : parts) {
        h5::File pf = h5::File::OpenReadOnly(part);
        const h5::Group part_runs = pf.root().OpenGroup("runs");
        if (runs.Has(run->id)) runs.Remove(run->id);
        runs.CopyFrom(part_runs, run->id, run->id);
        // The sweep's view of the run: its place in the expansion and the values it took.
        h5::Group g = runs.OpenGroup(run->id);
        g.SetAttribute("index", int64_t{run->index});
        g.Remove("axes");
        h5::Group axes = g.CreateGroup("axes");
        for (const auto& [key, value] : run->axes) axes.SetAttribute(key, value);
      }
      for (const RunRecord& r : failed) WriteRun(root, r);
    }
    fs::rename(tmp, out);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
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
  SweepOutcome outcome;
  std::vector<const PlannedRun*> selected;
  for (const PlannedRun& r : plan.runs) {
    if (!o.shard || r.index % o.shard->second == o.shard->first) selected.push_back(&r);
  }
  outcome.selected = static_cast<int>(selected.size());
  const ResultsHeader header = HeaderOf(plan, o);
  const std::string parts_dir = PartsFolder(o.out);

  // What is already done: complete runs in the results file, then complete part files.
  std::set<std::string> complete;
  if (fs::exists(o.out) || fs::exists(parts_dir)) {
    if (!o.resume) {
      throw std::invalid_argument(fmt::format(
          "{} exists (or its {} folder): pass --resume to continue that sweep, or choose another "
          "--out (nothing was overwritten)",
          o.out, fs::path(parts_dir).filename().string()));
    }
  }
  if (fs::exists(o.out)) {
    if (!h5::IsReadableHdf5(o.out)) {
      throw std::invalid_argument(o.out +
                                  " is not a readable HDF5 file; move it away to start over");
    }
    h5::File f = h5::File::OpenReadOnly(o.out);
    const h5::Group root = f.root();
    const ResultsHeader existing = ReadHeader(root);
    if (existing.sweep_id != header.sweep_id || existing.shard != header.shard) {
      throw std::invalid_argument(fmt::format(
          "{} holds another sweep (id {}, shard '{}'; this one is {}, shard '{}'): its runs or "
          "config differ; choose another --out",
          o.out, existing.sweep_id, existing.shard, header.sweep_id, header.shard));
    }
    const h5::Group runs = root.OpenGroup("runs");
    for (const std::string& id : runs.Children()) {
      if (runs.OpenGroup(id).StringAttribute("status") == "complete") complete.insert(id);
    }
  }
  fs::create_directories(parts_dir);
  std::vector<std::pair<const PlannedRun*, std::string>> to_commit;
  std::vector<RunRecord> failed_to_commit;
  std::deque<const PlannedRun*> queue;
  for (const PlannedRun* r : selected) {
    if (complete.count(r->id)) {
      ++outcome.skipped;
      continue;
    }
    const std::string part = (fs::path(parts_dir) / (r->id + ".h5")).string();
    if (fs::exists(part) && PartRunId(part) == r->id) {
      to_commit.emplace_back(r, part);  // finished by an earlier, interrupted call
      ++outcome.skipped;
      continue;
    }
    queue.push_back(r);
  }
  outcome.complete = outcome.skipped;
  if (outcome.skipped)
    log.info("resuming: {} of {} runs already complete", outcome.skipped, selected.size());

  const int cores = o.cores > 0 ? o.cores : UsableCores();
  const int jobs =
      std::max(1, std::min(o.jobs, static_cast<int>(std::max<size_t>(queue.size(), 1))));
  const int threads = std::max(1, cores / jobs);
  const std::string binary =
      o.airpilot_binary.empty() ? fs::read_symlink("/proc/self/exe").string() : o.airpilot_binary;
  log.info("sweep '{}' ({}): {} runs to do, {} at a time, {} VecEnv thread(s) each; output {}",
           plan.name, plan.id, queue.size(), jobs, threads, o.out);

  StopSignals signals;
  std::map<pid_t, Child> running;
  auto last_commit = std::chrono::steady_clock::now();
  double commit_cost_s = 0.0;
  const auto commit = [&] {
    if (to_commit.empty() && failed_to_commit.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    Commit(o.out, header, to_commit, failed_to_commit);
    for (const auto& [run, part] : to_commit) {
      std::error_code ec;
      fs::remove(part, ec);
      fs::remove((fs::path(parts_dir) / (run->id + ".log")).string(), ec);
    }
    to_commit.clear();
    failed_to_commit.clear();
    last_commit = std::chrono::steady_clock::now();
    commit_cost_s = std::chrono::duration<double>(last_commit - t0).count();
  };

  const auto start_child = [&](const PlannedRun* run) {
    Child c;
    c.run = run;
    c.toml = (fs::path(parts_dir) / (run->id + ".toml")).string();
    c.part = (fs::path(parts_dir) / (run->id + ".h5")).string();
    c.log = (fs::path(parts_dir) / (run->id + ".log")).string();
    c.work = (fs::path(parts_dir) / run->id).string();
    std::ofstream(c.toml) << run->config_toml;
    int pipe_fds[2];
    if (pipe2(pipe_fds, O_CLOEXEC) != 0)
      throw std::runtime_error("cannot make a pipe for a child run");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 1);
    posix_spawn_file_actions_addopen(&actions, 2, c.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    std::vector<std::string> args = {binary,       "run",          c.toml,
                                     "--out",      c.part,         "--work-dir",
                                     c.work,       "--threads",    std::to_string(threads),
                                     "--progress", "--videos-dir", o.out + ".videos"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int err = posix_spawn(&c.pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(pipe_fds[1]);
    if (err != 0) {
      close(pipe_fds[0]);
      throw std::runtime_error(fmt::format("cannot start {}: {}", binary, std::strerror(err)));
    }
    c.stdout_fd = pipe_fds[0];
    // Without it, an exit would be seen only at the next poll timeout: 100 ms per run.
    c.exit_fd = static_cast<int>(syscall(SYS_pidfd_open, c.pid, 0));
    progress.RunStarted(
        run->id, fmt::format("{} {}", run->id.substr(0, 8),
                             run->controller +
                                 (plan.seeds.size() > 1 ? fmt::format(" s{}", run->seed) : "")));
    log.debug("run {} (index {}) started as pid {}", run->id, run->index, c.pid);
    running.emplace(c.pid, std::move(c));
  };

  const auto finish_child = [&](Child& c, int status) {
    if (c.stdout_fd >= 0) close(c.stdout_fd);
    if (c.exit_fd >= 0) close(c.exit_fd);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && PartRunId(c.part) == c.run->id;
    progress.Clear();
    if (ok) {
      to_commit.emplace_back(c.run, c.part);
      ++outcome.complete;
      std::error_code ec;
      fs::remove(c.toml, ec);
      fs::remove_all(c.work, ec);
      log.info("run {} ({}, seed {}) complete", c.run->id, c.run->controller, c.run->seed);
    } else if (g_stop_signal) {
      log.warn("run {} stopped by the interruption; it will run again with --resume", c.run->id);
    } else {
      std::string why = ExitText(status);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) why = "it wrote no complete results file";
      const std::string tail = TailOf(c.log, 5);
      const std::string error = tail.empty() ? why : why + ": " + tail;
      failed_to_commit.push_back(FailedRecord(*c.run, error));
      ++outcome.failed;
      log.error("run {} ({}, seed {}) failed ({}); its log: {}", c.run->id, c.run->controller,
                c.run->seed, why, c.log);
    }
    progress.RunEnded(c.run->id, ok);
  };

  bool stopping = false;
  while (!running.empty() || (!queue.empty() && !stopping)) {
    if (g_stop_signal && !stopping) {
      stopping = true;
      progress.Clear();
      log.warn("{}: stopping; completed runs are kept", strsignal(g_stop_signal));
      for (auto& [pid, c] : running) kill(pid, SIGTERM);
    }
    while (!stopping && !queue.empty() && static_cast<int>(running.size()) < jobs) {
      start_child(queue.front());
      queue.pop_front();
    }
    std::vector<pollfd> fds;
    for (auto& [pid, c] : running) {
      if (c.stdout_fd >= 0) fds.push_back({c.stdout_fd, POLLIN, 0});
      if (c.exit_fd >= 0) fds.push_back({c.exit_fd, POLLIN, 0});
    }
    poll(fds.data(), fds.size(), 100);
    for (auto& [pid, c] : running) {
      if (c.stdout_fd < 0) continue;
      pollfd p{c.stdout_fd, POLLIN, 0};
      if (poll(&p, 1, 0) <= 0) continue;
      char buffer[4096];
      const ssize_t n = read(c.stdout_fd, buffer, sizeof(buffer));
      if (n <= 0) {
        close(c.stdout_fd);
        c.stdout_fd = -1;
        continue;
      }
      c.pending.append(buffer, n);
      size_t eol;
      while ((eol = c.pending.find('\n')) != std::string::npos) {
        std::istringstream line(c.pending.substr(0, eol));
        c.pending.erase(0, eol + 1);
        std::string word, phase;
        long done = 0, total = 0;
        if (line >> word >> phase >> done >> total && word == "progress") {
          progress.RunProgress(c.run->id, phase, done, total);
        }
      }
    }
    int status;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
      auto it = running.find(pid);
      if (it == running.end()) continue;
      finish_child(it->second, status);
      running.erase(it);
    }
    // Replacing the file costs a copy of it: commit at most every 20 x that cost.
    const double since =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_commit).count();
    if (since >= std::max(o.commit_interval_s, 20 * commit_cost_s)) commit();
    progress.Draw();
  }
  commit();
  if (!fs::exists(o.out)) Commit(o.out, header, {}, {});  // an empty sweep still gets its file
  progress.Clear();
  outcome.interrupted = g_stop_signal != 0 || !queue.empty();
  if (!outcome.interrupted && outcome.failed == 0) {
    std::error_code ec;
    fs::remove_all(parts_dir, ec);
  }
  return outcome;
}

}  // namespace airpilot
