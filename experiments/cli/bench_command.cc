// `airpilot bench`: model + env count + thread counts + time budget -> env, physics and bare
// mj_step rates per thread count, as a table or one JSON object.
#include <fmt/format.h>

#include <memory>

#include "experiments/cli/cli_common.h"
#include "experiments/cli/flag_overrides.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/param_format.h"
#include "experiments/results/json_writer.h"
#include "experiments/run/bench.h"
#include "experiments/sweep/sweep_bench.h"

namespace airpilot {
namespace {
struct BenchCommandOptions {
  CommonOptions common;
  std::string model;
  std::string sweep;
  std::string reference = "flight";
  BenchOptions bench;
};

int BenchSweepCommand(const BenchCommandOptions& o) {
  const SweepBenchResult r = BenchSweep(o.sweep, o.common.sets, o.bench.repeats);
  if (o.common.json) {
    JsonWriter j;
    j.BeginObject()
        .Value("sweep", o.sweep)
        .Value("runs", r.runs)
        .Value("repeats", o.bench.repeats)
        .Value("median_in_process_s", r.median_in_process_s)
        .Value("median_sweep_s", r.median_sweep_s)
        .Value("overhead", r.overhead)
        .Value("overhead_paired", r.overhead_paired)
        .BeginArray("in_process_s");
    for (double t : r.in_process_s) j.Value(nullptr, t);
    j.EndArray().BeginArray("sweep_s");
    for (double t : r.sweep_s) j.Value(nullptr, t);
    j.EndArray().EndObject();
    fmt::print("{}\n", j.str());
    return kExitOk;
  }
  fmt::print("{} runs, {} alternating rounds\n", r.runs, o.bench.repeats);
  for (size_t k = 0; k < r.sweep_s.size(); ++k) {
    fmt::print("round {}: in process {:.2f} s, airpilot sweep --jobs 1 {:.2f} s\n", k,
               r.in_process_s[k], r.sweep_s[k]);
  }
  fmt::print(
      "median: in process {:.2f} s, sweep {:.2f} s, overhead {:+.1f} % (median of the rounds' "
      "own overheads {:+.1f} %)\n",
      r.median_in_process_s, r.median_sweep_s, 100 * r.overhead, 100 * r.overhead_paired);
  return kExitOk;
}
}  // namespace

void RegisterBenchCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<BenchCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "step a VecEnv with the full cascade and compare with bare mj_step");
  AddCommonOptions(cmd, options->common);
  // --model, --envs and --threads stand for model.path, vec_env.num_envs and vec_env.threads,
  // whose rules check them (flag_overrides.h); --seconds and --repeats are the bench's own.
  cmd->add_option("--model", options->model, "MJCF scene (default: the config's model.path)");
  cmd->add_option("--envs", "environments in the VecEnv (vec_env.num_envs; default 8)")
      ->type_name("N");
  cmd->add_option("--threads", "measure 1..T threads (vec_env.threads; default 2)")->type_name("T");
  cmd->add_option("--seconds", options->bench.seconds,
                  "seconds per measurement (at least one step of every env); building the envs "
                  "comes on top, once per thread count (setup_s: about 0.6 ms per env)")
      ->check(FiniteRange(0.01, 3600.0));
  cmd->add_option("--repeats", options->bench.repeats, "alternating rounds (median reported)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--reference", options->reference,
                  "what bare mj_step steps: flight (the env's own states, default) or hover (the "
                  "hover keyframe at 30 deg yaw, 1 deg roll: the reference before 2026-12-19)")
      ->check(CLI::IsMember({"flight", "hover"}));
  cmd->add_option("--sweep", options->sweep,
                  "instead: time a sweep file's runs back to back in one process against "
                  "`airpilot sweep FILE --jobs 1` (the sweep overhead)");
  cmd->callback([options, exit_code, cmd] {
    *exit_code = RunGuarded("bench", [&] {
      if (!options->sweep.empty()) return BenchSweepCommand(*options);
      FlagOverrides flags(*cmd);
      if (!options->model.empty()) {
        flags.AddDerived(flags.Named("--model"),
                         "model.path=" + config::QuoteTomlString(options->model));
      }
      const bool envs = flags.Add("--envs", {"vec_env.num_envs"});
      const bool threads = flags.Add("--threads", {"vec_env.threads"});
      RunConfig run;
      std::vector<config::Section> sections = RunSections(run);
      config::LoadConfig(options->common.config, options->common.sets, sections, {}, flags.list());
      const EnvConfig& config = run.env;
      if (envs) options->bench.envs = config.vec_env.num_envs;
      if (threads) options->bench.max_threads = config.vec_env.threads;
      options->bench.reference =
          options->reference == "hover" ? BenchReference::kHover : BenchReference::kFlight;
      const std::vector<BenchResult> results = RunBench(config, options->bench);
      if (options->common.json) {
        JsonWriter j;
        j.BeginObject()
            .Value("model", ResolveScenePath(config.model, ModelCache().AirframeOf(config.model)))
            .Value("envs", options->bench.envs)
            .Value("seconds", options->bench.seconds)
            .Value("repeats", options->bench.repeats)
            .Value("reference", options->reference)
            .BeginArray("results");
        for (const BenchResult& r : results) {
          j.BeginObject()
              .Value("threads", r.threads)
              .Value("env_steps_per_s", r.env_steps_per_s)
              .Value("physics_steps_per_s", r.physics_steps_per_s)
              .Value("raw_mj_step_per_s", r.raw_mj_step_per_s)
              .Value("ratio", r.ratio)
              .Value("setup_s", r.setup_s);
          if (r.threads > 1) {
            j.Value("physics_scaling", r.physics_steps_per_s / results[0].physics_steps_per_s)
                .Value("raw_scaling", r.raw_mj_step_per_s / results[0].raw_mj_step_per_s);
          }
          j.EndObject();
        }
        j.EndArray().EndObject();
        fmt::print("{}\n", j.str());
      } else {
        fmt::print("{:>7} {:>15} {:>19} {:>17} {:>7} {:>9}\n", "threads", "env_steps/s",
                   "physics_steps/s", "raw_mj_step/s", "ratio", "setup_s");
        for (const BenchResult& r : results) {
          fmt::print("{:>7} {:>15.0f} {:>19.0f} {:>17.0f} {:>7.3f} {:>9.2f}\n", r.threads,
                     r.env_steps_per_s, r.physics_steps_per_s, r.raw_mj_step_per_s, r.ratio,
                     r.setup_s);
        }
      }
      return kExitOk;
    });
  });
}

}  // namespace airpilot
