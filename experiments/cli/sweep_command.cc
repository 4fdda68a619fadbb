// `airpilot sweep FILE --out results.h5`: a sweep file -> its runs (all, or one shard) on the
// local scheduler, or an sbatch job-array script (--emit-slurm) -> one HDF5 results file, a log
// file beside it, progress on stderr.
#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/atomic_file.h"
#include "common/output_lock.h"
#include "experiments/cli/cli_common.h"
#include "experiments/results/json_writer.h"
#include "experiments/sweep/sweep.h"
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

std::string EmitSlurm(const SweepPlan& plan, const SweepCommandOptions& o, const CLI::App& cmd) {
  SlurmSettings s = plan.slurm;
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
  std::string script = "#!/bin/bash\n";
  script += fmt::format("# airpilot sweep '{}' ({}): {} runs in {} shards; merge the shards with\n",
                        plan.name, plan.id, runs, shards);
  script += fmt::format("#   {} merge {}/{}.shard*.h5 --out {}\n", binary, dir.string(), stem,
                        out.string());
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
      "\"{}/{}.shard${{SLURM_ARRAY_TASK_ID}}.h5\" "
      "--jobs 1 --resume --log-level {}{}\n",
      ShellQuote(binary), ShellQuote(fs::absolute(o.file).string()), shards, dir.string(), stem,
      o.log_level, sets);
  const std::string path = o.emit_slurm;
  WriteFileAtomically(path, script);
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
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
  if (o.list) return ListSweep(o);
  const SweepPlan plan = PlanSweep(o.file, o.common.sets);
  if (o.out.empty())
    throw std::invalid_argument(
        "--out FILE is required (the results file, or the shards' name with --emit-slurm)");
  if (!o.emit_slurm.empty()) {
    const std::string path = EmitSlurm(plan, o, cmd);
    fmt::print("wrote {} (submit with: sbatch {})\n", path, path);
    return kExitOk;
  }
  const fs::path parent = fs::absolute(o.out).parent_path();
  if (!fs::is_directory(parent))
    throw std::invalid_argument(o.out + ": no such folder " + parent.string());
  if (access(parent.c_str(), W_OK) != 0)
    throw std::invalid_argument(o.out + ": folder " + parent.string() + " is not writable");
  SweepOptions options;
  options.out = o.out;
  options.jobs = o.jobs;
  options.resume = o.resume;
  if (!o.shard.empty()) options.shard = ParseShard(o.shard);
  options.log_level = o.log_level;
  options.commit_interval_s = o.commit_interval_s;
  // One sweep per output (two resumes of one sweep would race for its runs), held to the end.
  const OutputLock lock(o.out, "sweep");
  // The output check comes first, so that a refused sweep leaves no log file behind either.
  if (!o.resume && (fs::exists(o.out) || fs::exists(PartsFolder(o.out)))) {
    throw std::invalid_argument(o.out +
                                " exists (or its .parts folder): pass --resume to continue "
                                "that sweep, or choose another --out (nothing was overwritten)");
  }
  auto log = MakeLogger(o.out, o.log_level);
  int selected = 0;
  for (const PlannedRun& r : plan.runs)
    selected += !options.shard || r.index % options.shard->second == options.shard->first;
  SweepProgress progress(stderr, isatty(STDERR_FILENO), selected, 0);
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
        r.commit_error, o.out, PartsFolder(o.out));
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
  cmd->add_option("--out", options->out, "results file (HDF5); a log file is written beside it");
  cmd->add_option("--jobs,-j", options->jobs, "runs at a time; the cores are shared between them")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", options->resume, "skip runs already complete in --out, run the rest");
  cmd->add_option("--shard", options->shard, "i/N: run only the runs with index % N == i");
  cmd->add_option("--emit-slurm", options->emit_slurm,
                  "write an sbatch job-array script to this path instead of running");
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
