#include "experiments/sweep/run_worker.h"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/hdf5/h5.h"
#include "experiments/results/results_file.h"

namespace airpilot {

namespace fs = std::filesystem;

RunFiles::RunFiles(const std::string& parts_dir, const std::string& id)
    : toml((fs::path(parts_dir) / (id + ".toml")).string()),
      part((fs::path(parts_dir) / (id + ".h5")).string()),
      log((fs::path(parts_dir) / (id + ".log")).string()),
      work((fs::path(parts_dir) / id).string()) {}

std::string PartRunId(const std::string& part) {
  try {
    h5::File f = h5::File::OpenReadOnly(part);
    const std::vector<std::string> ids = RunIds(f.root());
    return ids.size() == 1 ? ids[0] : "";
  } catch (const std::exception&) {
    return "";
  }
}

RunWorker::RunWorker(const std::string& binary, int threads, const std::string& videos_dir,
                     const std::string& train_store, const std::string& learner)
    : kind_(learner) {
  ProcessOptions o;
  o.in = ProcessOptions::Stream::kPipe;
  o.out = ProcessOptions::Stream::kPipe;
  o.err = ProcessOptions::Stream::kCapture;  // the worker's own errors; runs write their logs
  std::vector<std::string> args{
      binary,         "worker",   "--threads",     std::to_string(threads),
      "--videos-dir", videos_dir, "--train-store", train_store};
  if (!learner.empty()) args.insert(args.end(), {"--learner", learner});
  process_ = std::make_unique<Subprocess>(args, o);
}

bool RunWorker::Queue(const PlannedRun& run, const std::string& parts_dir) {
  if (ended_ || jobs_.size() >= kDepth) return false;
  Job job{&run, RunFiles(parts_dir, run.id), false, std::nullopt};
  std::ofstream(job.files.toml) << run.config_toml;
  // Five NUL-terminated paths: `airpilot worker`'s job format (worker_command.cc). A default
  // model path (no file set it) resolves from the working folder first, as it did when planned.
  const std::string folder =
      run.config_folder.empty() ? std::filesystem::current_path().string() : run.config_folder;
  std::string text;
  for (const std::string* field : std::initializer_list<const std::string*>{
           &job.files.toml, &job.files.part, &job.files.work, &job.files.log, &folder}) {
    text += *field;
    text += '\0';
  }
  const SigpipeBlocker no_sigpipe;  // a worker that died meanwhile: EPIPE, not our death
  if (!process_->Write(text.data(), text.size())) return false;
  jobs_.push_back(std::move(job));
  return true;
}

void RunWorker::ReadProgress(const OnStarted& on_started, const OnProgress& on_progress) {
  const int fd = process_->stdout_fd();
  if (fd < 0) return;
  pollfd p{fd, POLLIN, 0};
  if (poll(&p, 1, 0) <= 0) return;
  char buffer[4096];
  const ssize_t n = read(fd, buffer, sizeof(buffer));
  if (n <= 0) {
    process_->CloseStdout();
    return;
  }
  pending_.append(buffer, n);
  // The job the worker runs now: the first not finished, if it has started.
  auto current = [this]() -> Job* {
    for (Job& job : jobs_) {
      if (!job.code) return job.started ? &job : nullptr;
    }
    return nullptr;
  };
  size_t eol;
  while ((eol = pending_.find('\n')) != std::string::npos) {
    std::istringstream line(pending_.substr(0, eol));
    pending_.erase(0, eol + 1);
    std::string word, phase;
    if (!(line >> word >> phase)) continue;
    long done = 0, total = 0;
    int code = 0;
    if (word == "progress" && line >> done >> total) {
      if (const Job* job = current()) on_progress(*job->run, phase, done, total);
    } else if (word == "worker" && phase == "started") {
      for (Job& job : jobs_) {
        if (!job.started) {
          job.started = true;
          ever_started_ = true;
          on_started(*job.run);
          break;
        }
      }
    } else if (word == "worker" && phase == "finished" && line >> code) {
      if (Job* job = current()) job->code = code;
    }
  }
}

std::optional<RunWorker::Finished> RunWorker::TakeFinished() {
  if (!ended_) {
    ended_ = process_->TryWait();
    // Ended: read what it wrote last, in case its last lines came too.
    if (ended_) {
      ReadProgress([](const PlannedRun&) {},
                   [](const PlannedRun&, const std::string&, long, long) {});
    }
  }
  if (jobs_.empty()) return std::nullopt;
  Job& front = jobs_.front();
  ProcessResult result;
  if (front.code) {
    result.exit_code = *front.code;
  } else if (ended_ && front.started) {
    result = *ended_;
  } else {
    return std::nullopt;
  }
  Finished done{front.run, front.files, result};
  jobs_.pop_front();
  return done;
}

std::vector<const PlannedRun*> RunWorker::TakeUnstarted() {
  std::vector<const PlannedRun*> runs;
  if (!ended_ || (!jobs_.empty() && jobs_.front().started)) return runs;
  for (const Job& job : jobs_) runs.push_back(job.run);
  jobs_.clear();
  return runs;
}

}  // namespace airpilot
