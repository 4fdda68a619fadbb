// `airpilot worker`: a sweep's child that runs several runs in turn, so that a sweep of short runs
// pays a process start (dynamic loading, the first model parse) once per worker instead of once
// per run. stdin: one job per run, five NUL-terminated paths (the run's config, results file,
// checkpoint folder, log, and the folder its model.path resolves from: that of the sweep file or
// base that set it; no path holds a NUL, so no quoting is needed). Each job is
// `airpilot run FILE --out OUT --progress` with its stderr in LOG, between the lines
// "worker started" and "worker finished CODE" (its exit code) on stdout. The worker exits at the
// end of stdin, and after a run that rendered (a process keeps the GL backend it first used); a
// run with train.learner = sb3 replaces it with the Python learner, whose exit ends that run.
// With --learner sb3 (the sweep's worker for SB3 runs) it becomes at once the Python learner's
// worker (`python3 -m airpilot.sb3_run --worker`: the same jobs and lines, torch and SB3 imported
// once for all its runs); when that cannot start (no Python package in this build), it runs the
// jobs itself, each failing as `airpilot run` fails it.
// Not for users: hidden from --help.
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "envs/render/gl_context.h"
#include "experiments/cli/run_command.h"

namespace airpilot {
namespace {

struct WorkerOptions {
  std::string videos_dir;
  std::string train_store;
  std::string learner;  // "sb3": the Python learner's worker
  int threads = 0;
};

// Points this process's stderr at `path` while alive (the run's log), then back.
class StderrTo {
 public:
  explicit StderrTo(const std::string& path) {
    std::fflush(stderr);
    saved_ = dup(2);
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      dup2(fd, 2);
      close(fd);
    }
  }
  ~StderrTo() {
    std::fflush(stderr);
    if (saved_ >= 0) dup2(saved_, 2), close(saved_);
  }
  StderrTo(const StderrTo&) = delete;
  StderrTo& operator=(const StderrTo&) = delete;

 private:
  int saved_ = -1;
};

// One job: file, out, work dir, log, config folder -> the run's exit code.
int RunJob(const WorkerOptions& w, const std::array<std::string, 5>& job,
           const std::shared_ptr<ModelCache>& models) {
  for (const std::string& field : job) {
    if (field.empty()) {
      fmt::print(stderr,
                 "airpilot worker: a job needs five non-empty paths (config, out, work "
                 "dir, log, config folder)\n");
      return kExitBadInput;
    }
  }
  RunCommandOptions o;
  o.file = job[0];
  o.out = job[1];
  o.work_dir = job[2];
  o.videos_dir = w.videos_dir;
  o.config_folder = job[4];
  o.train_store = w.train_store;
  o.threads = w.threads;
  o.progress = true;
  o.models = models;
  const StderrTo log(job[3]);
  return RunGuarded("run", [&] { return RunOne(o); });
}

int RunWorker(const WorkerOptions& w) {
  // Die with the sweep, as a run's child does (run_command.cc).
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() == 1) return kExitFailure;
  if (w.learner == "sb3") {
    std::vector<std::string> args = {"--worker", "--videos-dir", w.videos_dir, "--train-store",
                                     w.train_store};
    if (w.threads > 0) args.insert(args.end(), {"--threads", std::to_string(w.threads)});
    try {
      ExecPythonLearner(args);
    } catch (const std::exception& e) {
      fmt::print(stderr, "airpilot worker: {}; running the jobs here\n", e.what());
    }
  }
  const auto models = std::make_shared<ModelCache>();  // each model parsed once per worker
  for (;;) {
    std::array<std::string, 5> job;
    for (std::string& field : job) std::getline(std::cin, field, '\0');
    if (!std::cin) break;  // the end of the input (a partial job is no job)
    fmt::print("worker started\n");
    std::fflush(stdout);
    const int code = RunJob(w, job, models);
    fmt::print("worker finished {}\n", code);
    std::fflush(stdout);
    if (!render::GlContext::ProcessBackend().empty()) break;  // the next run gets a fresh one
  }
  return kExitOk;
}

}  // namespace

void RegisterWorkerCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<WorkerOptions>();
  CLI::App* cmd = app.add_subcommand("worker", "a sweep's child: runs from stdin, one at a time");
  cmd->group("");  // hidden: the sweep starts it
  cmd->add_option("--videos-dir", options->videos_dir, "folder for the runs' [render] videos");
  cmd->add_option("--train-store", options->train_store, "the runs' shared training store");
  cmd->add_option("--threads", options->threads, "VecEnv threads")->check(CLI::Range(1, 1024));
  cmd->add_option("--learner", options->learner, "sb3: the Python learner's worker")
      ->check(CLI::IsMember({"sb3"}));
  cmd->callback([options, exit_code] {
    *exit_code = RunGuarded("worker", [&] { return RunWorker(*options); });
  });
}

}  // namespace airpilot
