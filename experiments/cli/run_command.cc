// `airpilot run CONFIG --out run.h5`: one run (a config file, or a run's resolved config) ->
// train if needed, evaluate, store -> a results file holding that run. A sweep's children are
// this command; with --progress it prints "progress PHASE DONE TOTAL" lines on stdout.
#include <fmt/format.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>

#include "experiments/cli/cli_common.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/toml_writer.h"
#include "experiments/sweep/run_executor.h"
#include "experiments/sweep/sweep.h"

namespace airpilot {
namespace {

struct RunCommandOptions {
  CommonOptions common;
  std::string file;
  std::string out;
  std::string work_dir;
  std::string videos_dir;
  int threads = 0;
  bool progress = false;
};

int RunOne(const RunCommandOptions& o) {
  if (o.progress) {
    // A sweep's child: die with the sweep, so that a killed sweep leaves no run behind that
    // could race a resumed one for the same output.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() == 1) return kExitFailure;
  }
  RunConfig config;
  auto models = std::make_shared<ModelCache>();
  std::vector<config::Section> sections = RunSections(config, models);
  config::LoadConfig(o.file, o.common.sets, sections, {"sweep"});
  DeriveRunConfig(config);
  const std::string toml = config::ToToml(sections);
  const std::string id = StableId(toml);
  namespace fs = std::filesystem;
  CheckNewOutputFile(o.out);
  RunOptions options;
  options.work_dir = o.work_dir.empty() ? o.out + ".work" : o.work_dir;
  options.threads = o.threads;
  options.videos_dir = o.videos_dir.empty() ? o.out + ".videos" : o.videos_dir;
  if (o.progress) {
    options.on_progress = [](const RunProgress& p) {
      fmt::print("progress {} {} {}\n", p.phase, p.done, p.total);
      std::fflush(stdout);
    };
  }
  RunRecord record = ExecuteRun(config, toml, options, models);
  ResultsHeader header;
  header.sweep_id = StableId(id);
  header.sweep_name = "run " + id;
  header.sweep_config_toml = toml;
  header.software_version = SoftwareVersion();
  header.git_commit = GitCommit();
  header.runs_planned = 1;
  WriteResultsFileAtomically(o.out, header, {record});
  if (o.work_dir.empty()) fs::remove_all(options.work_dir);
  const EvaluationSummary& s = record.evaluation.summary;
  if (o.common.json) {
    fmt::print(
        "{{\"id\": \"{}\", \"out\": \"{}\", \"wall_s\": {}, \"effective_speed_mps\": {}, "
        "\"nav_error_m\": {}, \"success_rate\": {}}}\n",
        id, o.out, record.wall_s, s.effective_speed_mps, s.nav_error_m, s.success_rate);
  } else if (!o.progress) {
    fmt::print(
        "run {} ({}, seed {}) in {:.2f} s -> {}: settled {:.0f} %, nav_error {:.3f} m, "
        "effective_speed {:.3f} m/s\n",
        id, record.controller, record.seed, record.wall_s, o.out, 100 * s.success_rate,
        s.nav_error_m, s.effective_speed_mps);
  }
  return kExitOk;
}

}  // namespace

void RegisterRunCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "one experiment run: train if the controller needs it, evaluate, write an HDF5 file");
  cmd->add_option("file", options->file, "run config (TOML; a sweep file runs its base)");
  AddCommonOptions(cmd, options->common);
  cmd->add_option("--out", options->out, "results file to write (HDF5)")->required();
  cmd->add_option("--work-dir", options->work_dir, "folder for training checkpoints (kept)");
  cmd->add_option("--videos-dir", options->videos_dir,
                  "folder for the [render] videos (default: beside --out, OUT.videos)");
  cmd->add_option("--threads", options->threads, "VecEnv threads")->check(CLI::Range(1, 1024));
  cmd->add_flag("--progress", options->progress, "print progress lines on stdout");
  cmd->callback(
      [options, exit_code] { *exit_code = RunGuarded("run", [&] { return RunOne(*options); }); });
}

}  // namespace airpilot
