// `airpilot run CONFIG --out run.h5`: one run (a config file, or a run's resolved config) ->
// train if needed, evaluate, store -> a results file holding that run. A sweep's children are
// this command; with --progress it prints "progress PHASE DONE TOTAL" lines on stdout.
#include "experiments/cli/run_command.h"

#include <fmt/format.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "common/output_lock.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/controllers.h"
#include "experiments/config/toml_writer.h"
#include "experiments/sweep/run_config.h"
#include "experiments/sweep/run_executor.h"
#include "experiments/sweep/sweep.h"

namespace airpilot {
namespace {

// The folder holding the airpilot Python package, found beside the command as CMake puts it:
// PREFIX/lib/python3/dist-packages once installed, build/python in a build tree; "" when neither.
std::string PythonPackageFolder(std::string* tried) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path bin = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& dir :
       {bin / ".." / "lib" / "python3" / "dist-packages", bin / ".." / "python"}) {
    const fs::path folder = dir.lexically_normal();
    *tried += (tried->empty() ? "" : ", ") + (folder / "airpilot").string();
    if (fs::exists(folder / "airpilot" / "sb3_run.py", ec)) return folder.string();
  }
  return "";
}

}  // namespace

void ExecPythonLearner(const std::vector<std::string>& module_args) {
  std::string tried;
  const std::string package = PythonPackageFolder(&tried);
  if (package.empty()) {
    throw BadInputError(
        "train.learner = \"sb3\" needs the airpilot Python package, "
        "which this build lacks (tried " +
        tried + "; build with -DAIRPILOT_BUILD_PYTHON=ON)");
  }
  const char* inherited = std::getenv("PYTHONPATH");
  const std::string path = package + (inherited && *inherited ? ":" + std::string(inherited) : "");
  setenv("PYTHONPATH", path.c_str(), 1);
  // One thread for the learner's torch, OpenMP and BLAS (sb3_run.py sets torch's own counts;
  // --threads is the VecEnv's): SB3's small networks gain nothing from more, and idle OpenMP
  // workers spin on the core a sweep gave another run. Set before python3 starts, since
  // OpenMP and OpenBLAS read them once, when numpy or torch loads them.
  for (const char* name : {"OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"}) {
    setenv(name, "1", 1);
  }
  std::vector<std::string> args = {"/usr/bin/python3", "-m", "airpilot.sb3_run"};
  args.insert(args.end(), module_args.begin(), module_args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  execv(argv[0], argv.data());
  throw std::runtime_error(std::string("cannot start /usr/bin/python3: ") + std::strerror(errno));
}

namespace {

// train.learner = "sb3": this process becomes `/usr/bin/python3 -m airpilot.sb3_run` (exec, so a
// sweep's child, a Slurm task and a user's command line all get the same process, its progress
// lines, log and exit status) with the resolved config written beside the work folder.
int HandToSb3(const RunCommandOptions& o, const std::string& toml, const std::string& file) {
  namespace fs = std::filesystem;
  const std::string work_dir = o.work_dir.empty() ? o.out + ".work" : o.work_dir;
  fs::create_directories(work_dir);
  const std::string config_path = (fs::path(work_dir) / "run.toml").string();
  {
    std::ofstream file(config_path, std::ios::trunc);
    file << toml;
    file.close();
    if (!file) throw std::runtime_error(config_path + ": cannot write the run's config");
  }
  std::vector<std::string> args = {config_path, "--out", o.out};
  if (!o.work_dir.empty()) args.insert(args.end(), {"--work-dir", o.work_dir});
  // The config is copied into the work folder: its paths still resolve from where it was.
  std::error_code ec;
  const std::string folder = !o.config_folder.empty()
                                 ? o.config_folder
                                 : fs::absolute(file, ec).parent_path().lexically_normal().string();
  args.insert(args.end(), {"--config-folder", folder});
  if (!o.videos_dir.empty()) args.insert(args.end(), {"--videos-dir", o.videos_dir});
  if (!o.train_store.empty()) args.insert(args.end(), {"--train-store", o.train_store});
  if (o.threads > 0) args.insert(args.end(), {"--threads", std::to_string(o.threads)});
  if (o.progress) args.push_back("--progress");
  if (o.common.json) args.push_back("--json");
  ExecPythonLearner(args);
  return kExitFailure;  // not reached: ExecPythonLearner replaces this process or throws
}

}  // namespace

int RunOne(const RunCommandOptions& o) {
  if (o.progress) {
    // A sweep's child: die with the sweep, so that a killed sweep leaves no run behind that
    // could race a resumed one for the same output.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() == 1) return kExitFailure;
  }
  // The run's config is FILE or --config (as for eval and train), never silently neither.
  if (!o.common.config.empty() && !o.file.empty()) {
    throw BadInputError("run: the config given twice (FILE " + o.file + " and --config " +
                        o.common.config + "); give it once");
  }
  const std::string& file = o.file.empty() ? o.common.config : o.file;
  auto models = o.models ? o.models : std::make_shared<ModelCache>();
  std::string toml;
  RunConfig config = LoadRunConfig(file, o.common.sets, models, toml, o.config_folder);
  const std::string id = RunId(toml, ReadRunInputs(config.env.model));
  namespace fs = std::filesystem;
  OutputLock lock(o.out, "run");  // one writer per output: before the check that it is new
  CheckNewOutputFile(o.out);
  if (config.train.learner == "sb3" && FindController(config.run.controller).needs_policy) {
    lock.KeepAcrossExec();  // the learner holds it until it has written --out
    return HandToSb3(o, toml, file);
  }
  RunOptions options;
  options.work_dir = o.work_dir.empty() ? o.out + ".work" : o.work_dir;
  options.threads = o.threads;
  options.videos_dir = o.videos_dir.empty() ? o.out + ".videos" : o.videos_dir;
  options.train_store = o.train_store;
  options.on_warning = [](const std::string& message) {
    fmt::print(stderr, "warning: {}\n", message);
  };
  if (o.progress) {
    options.on_progress = [](const RunProgress& p) {
      fmt::print("progress {} {} {}\n", p.phase, p.done, p.total);
      std::fflush(stdout);
    };
  }
  RunRecord record = ExecuteRun(config, toml, options, models);
  WriteRunFile(o.out, toml, record);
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

void RegisterRunCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "one experiment run: train if the controller needs it, evaluate, write an HDF5 file");
  cmd->add_option("file", options->file, "run config (TOML; a sweep file runs its base)");
  AddCommonOptions(cmd, options->common);
  cmd->add_option("--out", options->out, "results file to write (HDF5)")
      ->required()
      ->check(NonEmptyPath());
  cmd->add_option("--work-dir", options->work_dir, "folder for training checkpoints (kept)");
  cmd->add_option("--videos-dir", options->videos_dir,
                  "folder for the [render] videos (default: beside --out, OUT.videos)");
  cmd->add_option("--train-store", options->train_store,
                  "folder of trained-policy snapshots shared with other runs: a run whose "
                  "training another run already did (or did in part) starts from it");
  cmd->add_option("--threads", options->threads, "VecEnv threads")->check(CLI::Range(1, 1024));
  cmd->add_flag("--progress", options->progress, "print progress lines on stdout");
  cmd->callback(
      [options, exit_code] { *exit_code = RunGuarded("run", [&] { return RunOne(*options); }); });
}

}  // namespace airpilot
