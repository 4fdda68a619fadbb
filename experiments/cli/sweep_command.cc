// `airpilot sweep FILE --out results.h5`: a sweep file -> its runs (all, or one shard) on the
// local scheduler, or an sbatch job-array script (--emit-slurm) -> one HDF5 results file, a log
// file beside it, progress on stderr.
#include <fmt/format.h>
#include <signal.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_lock.h"
#include "common/stop_token.h"
#include "experiments/cli/cli_common.h"
#include "experiments/cli/stop_signals.h"
#include "experiments/results/json_writer.h"
#include "experiments/sweep/shard.h"
#include "experiments/sweep/sweep.h"
#include "experiments/sweep/sweep_reader.h"
#include "experiments/sweep/sweep_scheduler.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

struct SweepCommandOptions {
  CommonOptions common;
  std::string file;
  std::string out;
  int jobs = 1;
  bool resume = false;
  std::string shard;
  std::string emit_slurm;
  int shards = 0;
  SlurmSettings slurm_flags;
  bool list = false;
  std::string log_level = "info";
  double commit_interval_s = 2.0;
};

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A value that goes into one line of the script (an #SBATCH line, a comment): a newline would
// start a shell line of its own, so any control character is refused, naming where it came from.
void RefuseControlCharacters(const std::string& what, const std::string& value) {
  if (HasControlCharacter(value)) {
    throw BadInputError(what + " " + ShellQuote(value) +
                        ": holds a newline or other control character, which cannot go "
                        "into a line of the Slurm script (nothing was written)");
  }
}

// The script file, checked before anything is written: a non-empty path, not there yet, in a
// folder that exists and is writable.
void CheckScriptPath(const std::string& path) {
  if (path.empty()) throw BadInputError("--emit-slurm: an empty path; give the script's file name");
  std::error_code ec;
  if (fs::symlink_status(path, ec).type() != fs::file_type::not_found) {
    throw BadInputError("--emit-slurm " + path +
                        ": exists (nothing was overwritten); choose another name");
  }
  const fs::path folder = fs::absolute(path).parent_path();
  if (!fs::is_directory(folder))
    throw BadInputError("--emit-slurm " + path + ": no such folder " + folder.string());
  if (access(folder.c_str(), W_OK) != 0) {
    throw BadInputError("--emit-slurm " + path + ": folder " + folder.string() +
                        " is not writable");
  }
}

// Writes the script to `path` only if nothing is there: it is written whole under a temporary
// name, then hard-linked to `path`, which fails rather than replace a file that appeared since
// the check (renamed where the file system has no hard links: the check then stands alone).
void WriteNewScript(const std::string& path, const std::string& script) {
  RemoveDeadTemps(path);  // a killed --emit-slurm's
  const std::string tmp = TempName(path);
  WriteFileAtomically(tmp, script);
  std::error_code ec;
  fs::permissions(tmp, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  int error = ec ? ec.value() : 0;
  if (!error && ::link(tmp.c_str(), path.c_str()) == 0) {
    ::unlink(tmp.c_str());
    return;
  }
  if (!error) error = errno;
  if (error == EPERM || error == EOPNOTSUPP || error == ENOSYS || error == EMLINK) {
    if (::rename(tmp.c_str(), path.c_str()) == 0) return;
    error = errno;
  }
  ::unlink(tmp.c_str());
  if (error == EEXIST) {
    throw BadInputError("--emit-slurm " + path +
                        ": exists (nothing was overwritten); choose another name");
  }
  throw std::runtime_error("--emit-slurm " + path + ": cannot create it: " + std::strerror(error));
}

std::string EmitSlurm(const SweepPlan& plan, const SweepCommandOptions& o, const CLI::App& cmd) {
  SlurmSettings s = plan.slurm;  // [sweep.slurm]'s texts were checked where they are written
  if (cmd.count("--partition")) s.partition = o.slurm_flags.partition;
  if (cmd.count("--time")) s.time = o.slurm_flags.time;
  if (cmd.count("--cpus-per-task")) s.cpus_per_task = o.slurm_flags.cpus_per_task;
  if (cmd.count("--mem")) s.mem = o.slurm_flags.mem;
  if (cmd.count("--account")) s.account = o.slurm_flags.account;
  if (cmd.count("--max-parallel")) s.max_parallel = o.slurm_flags.max_parallel;
  const int runs = static_cast<int>(plan.runs.size());
  const int shards = o.shards > 0 ? std::min(o.shards, runs) : runs;
  const fs::path out = fs::absolute(o.out);
  const std::string stem = out.stem().string();
  const fs::path dir = out.parent_path();
  const std::string binary = fs::read_symlink("/proc/self/exe").string();
  if (HasControlCharacter(binary))
    throw std::runtime_error("the airpilot binary's path " + ShellQuote(binary) +
                             " holds a control character: cannot write it into a script");
  // Every value that goes into a line of its own. A name from the file's stem has not been
  // checked by the sweep reader (a [sweep] name has).
  RefuseControlCharacters("--out", out.string());
  RefuseControlCharacters("the sweep's name (sweep.name, or the file's name without one)",
                          plan.name);
  RefuseControlCharacters("--time", s.time);
  RefuseControlCharacters("--mem", s.mem);
  RefuseControlCharacters("--partition", s.partition);
  RefuseControlCharacters("--account", s.account);
  const std::string path = o.emit_slurm;
  CheckScriptPath(path);
  // Every path is single-quoted, so that no shell expansion happens in it: only
  // ${SLURM_ARRAY_TASK_ID}, which stands outside the quotes, is expanded.
  const std::string shards_prefix = (dir / stem).string() + ".shard";
  std::string script = "#!/bin/bash\n";
  script += fmt::format("# airpilot sweep {} ({}): {} runs in {} shards; merge the shards with\n",
                        ShellQuote(plan.name), plan.id, runs, shards);
  script += fmt::format("#   {} merge {}*.h5 --out {}\n", ShellQuote(binary),
                        ShellQuote(shards_prefix), ShellQuote(out.string()));
  script += fmt::format("#SBATCH --job-name=airpilot-{}\n", plan.name);
  script += fmt::format("#SBATCH --array=0-{}{}\n", shards - 1,
                        s.max_parallel > 0 ? fmt::format("%{}", s.max_parallel) : "");
  script += fmt::format("#SBATCH --cpus-per-task={}\n#SBATCH --mem={}\n#SBATCH --time={}\n",
                        s.cpus_per_task, s.mem, s.time);
  if (!s.partition.empty()) script += fmt::format("#SBATCH --partition={}\n", s.partition);
  if (!s.account.empty()) script += fmt::format("#SBATCH --account={}\n", s.account);
  script += fmt::format("#SBATCH --output={}/{}.slurm-%A_%a.out\n", dir.string(), stem);
  script += "set -euo pipefail\n";
  std::string sets;
  for (const std::string& set : o.common.sets) sets += " --set " + ShellQuote(set);
  // --resume: a requeued or restarted task continues its shard instead of refusing.
  script += fmt::format(
      "exec {} sweep {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --out "
      "{}\"${{SLURM_ARRAY_TASK_ID}}\"{} "
      "--jobs 1 --resume --log-level {}{}\n",
      ShellQuote(binary), ShellQuote(fs::absolute(o.file).string()), shards,
      ShellQuote(shards_prefix), ShellQuote(".h5"), ShellQuote(o.log_level), sets);
  WriteNewScript(path, script);
  return path;
}

std::shared_ptr<spdlog::logger> MakeLogger(const std::string& out, const std::string& level) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(out + ".log");
  auto log = std::make_shared<spdlog::logger>("sweep", spdlog::sinks_init_list{console, file});
  log->set_level(spdlog::level::from_str(level));
  file->set_level(spdlog::level::debug);  // the file keeps everything
  log->flush_on(spdlog::level::info);
  return log;
}

// --list: the runs printed as they are expanded, one held at a time, so that listing a large
// sweep costs no more memory than a small one; the sweep id, a hash of every run id, comes last.
int ListSweep(const SweepCommandOptions& o) {
  const SweepPlan plan = ReadSweep(o.file, o.common.sets);
  if (o.common.json) {
    // One JSON object, written in pieces: its head, each run, then the id.
    JsonWriter head;
    head.BeginObject().Value("sweep", plan.name).Value("runs_planned", long{plan.run_count});
    std::string text = head.str();
    fmt::print("{},\"runs\":[", text.substr(0, text.size() - 1));
    bool first = true;
    const std::string id = ExpandSweep(plan, o.common.sets, [&](PlannedRun&& r) {
      JsonWriter j;
      j.BeginObject()
          .Value("index", r.index)
          .Value("id", r.id)
          .Value("controller", r.controller)
          .Value("seed", r.seed)
          .EndObject();
      fmt::print("{}{}", first ? "" : ",", j.str());
      first = false;
    });
    JsonWriter tail;
    tail.BeginObject().Value("id", id);
    text = tail.str();
    fmt::print("],{}\n", text.substr(1));
    return kExitOk;
  }
  fmt::print("sweep '{}': {} runs\n", plan.name, plan.run_count);
  const std::string id = ExpandSweep(plan, o.common.sets, [](PlannedRun&& r) {
    std::string axes;
    for (const auto& [k, v] : r.axes) axes += fmt::format(" {}={}", k, v);
    fmt::print("{:>4} {} {:<13}{}\n", r.index, r.id, r.controller, axes);
  });
  fmt::print("sweep id {}\n", id);
  return kExitOk;
}

int RunSweepCommand(const SweepCommandOptions& o, const CLI::App& cmd) {
  // A sweep's config is its file (with `base = ...` for a shared one): a --config beside it
  // would be silently ignored.
  if (!o.common.config.empty()) {
    throw BadInputError("--config " + o.common.config +
                        ": a sweep takes its config from FILE (put shared tables in a "
                        "base: base = \"other.toml\"); --set still applies to every run");
  }
  if (o.list) return ListSweep(o);
  // The flags first (given, even empty, they count): an empty --emit-slurm or --shard ran the
  // whole sweep here.
  const bool emit = cmd.count("--emit-slurm") > 0;
  if (emit) CheckScriptPath(o.emit_slurm);
  std::optional<std::pair<int, int>> shard;
  if (cmd.count("--shard")) shard = ParseShard(o.shard);
  const SweepPlan plan = PlanSweep(o.file, o.common.sets);
  if (o.out.empty())
    throw BadInputError(
        "--out FILE is required (the results file, or the shards' name with --emit-slurm)");
  if (emit) {
    const std::string path = EmitSlurm(plan, o, cmd);
    fmt::print("wrote {} (submit with: sbatch {})\n", path, path);
    return kExitOk;
  }
  // Through a symlink, the file it leads to: its parts folder and log go beside it, so the sweep
  // is one whichever name a resume gives it (and the link stays a link).
  const std::string out = FollowSymlinks(o.out);
  const fs::path parent = fs::absolute(out).parent_path();
  if (!fs::is_directory(parent)) throw BadInputError(o.out + ": no such folder " + parent.string());
  if (access(parent.c_str(), W_OK) != 0)
    throw BadInputError(o.out + ": folder " + parent.string() + " is not writable");
  SweepOptions options;
  options.out = out;
  options.jobs = o.jobs;
  options.resume = o.resume;
  options.shard = shard;
  options.log_level = o.log_level;
  options.commit_interval_s = o.commit_interval_s;
  // One sweep per output (two resumes of one sweep would race for its runs), held to the end.
  const OutputLock lock(o.out, "sweep");
  // The output check comes first, so that a refused sweep leaves no log file behind either.
  if (!o.resume && (fs::exists(out) || fs::exists(PartsFolder(out)))) {
    throw BadInputError(o.out +
                        " exists (or its .parts folder): pass --resume to continue "
                        "that sweep, or choose another --out (nothing was overwritten)");
  }
  auto log = MakeLogger(out, o.log_level);
  int selected = 0;
  for (const PlannedRun& r : plan.runs)
    selected += !options.shard || r.index % options.shard->second == options.shard->first;
  SweepProgress progress(stderr, isatty(STDERR_FILENO), selected, 0);
  // Held through the last commit: a Ctrl-C that comes after the last run, while the results file
  // is written, still ends the sweep cleanly (the commit completes) instead of killing it.
  StopToken stop;
  options.stop = &stop;
  const StopOnSignals signals(stop);
  const SweepOutcome r = RunSweep(plan, options, progress, *log);
  if (o.common.json) {
    JsonWriter j;
    j.BeginObject()
        .Value("sweep", plan.name)
        .Value("id", plan.id)
        .Value("out", o.out)
        .Value("runs", r.selected)
        .Value("complete", r.complete)
        .Value("failed", r.failed)
        .Value("skipped", r.skipped)
        .Value("interrupted", r.interrupted)
        .EndObject();
    fmt::print("{}\n", j.str());
  }
  if (!r.commit_error.empty()) {
    log->error(
        "cannot write the results file: {}. Nothing is lost: {} stays as it was, the runs "
        "completed since are kept in {}; free some space, then rerun with --resume",
        r.commit_error, o.out, PartsFolder(out));
    return kExitFailure;
  }
  log->info("{}: {} of {} runs complete, {} failed{}", o.out, r.complete, r.selected, r.failed,
            r.interrupted ? "; interrupted: rerun with --resume to finish" : "");
  if (r.interrupted || r.failed > 0) return kExitFailure;
  return kExitOk;
}

}  // namespace

void RegisterSweepCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "run every run of a sweep file into one HDF5 file");
  cmd->add_option("file", options->file, "sweep file (TOML with a [sweep] table)")->required();
  AddCommonOptions(cmd, options->common);
  cmd->add_option("--out", options->out, "results file (HDF5); a log file is written beside it")
      ->check(NonEmptyPath());
  cmd->add_option("--jobs,-j", options->jobs, "runs at a time; the cores are shared between them")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", options->resume, "skip runs already complete in --out, run the rest");
  cmd->add_option("--shard", options->shard, "i/N: run only the runs with index % N == i");
  cmd->add_option("--emit-slurm", options->emit_slurm,
                  "write an sbatch job-array script to this new file instead of running");
  cmd->add_option("--shards", options->shards,
                  "with --emit-slurm: array tasks (default: one per run)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--partition", options->slurm_flags.partition,
                  "with --emit-slurm: Slurm partition");
  cmd->add_option("--time", options->slurm_flags.time, "with --emit-slurm: time limit per task");
  cmd->add_option("--cpus-per-task", options->slurm_flags.cpus_per_task, "with --emit-slurm")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--mem", options->slurm_flags.mem, "with --emit-slurm: memory per task");
  cmd->add_option("--account", options->slurm_flags.account, "with --emit-slurm");
  cmd->add_option("--max-parallel", options->slurm_flags.max_parallel,
                  "with --emit-slurm: array tasks running at once (0: no limit)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--commit-interval", options->commit_interval_s,
                  "seconds between rewrites of the results file with the runs finished since "
                  "(also at most every 20 x the cost of a rewrite)")
      ->check(FiniteRange(0.0, 86400.0));
  cmd->add_flag("--list", options->list, "print the expanded runs and their ids, run nothing");
  cmd->add_option("--log-level", options->log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  cmd->callback([options, exit_code, cmd] {
    *exit_code = RunGuarded("sweep", [&] { return RunSweepCommand(*options, *cmd); });
  });
}

}  // namespace airpilot
