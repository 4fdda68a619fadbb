// Sweep: a TOML file (base config + overrides + [sweep] axes, groups and seeds) -> for each group
// the cartesian product of the shared axes and the group's -> one resolved RunConfig per run,
// each with a stable id (a hash of its resolved config and of the model files it reads) -> the plan
// the scheduler, the shards and the Slurm script work from.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.h"
#include "common/params.h"
#include "experiments/config/env_setup.h"
#include "experiments/sweep/run_inputs.h"

namespace airpilot {

struct SweepAxis {
  std::string key;  // "section.key"
  // Each value as `--set` takes it and the runs' axes/ attributes hold it: a string as itself
  // (no quotes), any other value as TOML text.
  std::vector<std::string> values;
  std::vector<std::string> toml;   // each value as TOML text (strings quoted and escaped)
  std::vector<std::string> where;  // file:line:column of each value
};

// [sweep.groups.NAME]: axes that apply to this group's runs only, inside the shared axes. A sweep
// with groups is the union of their products: e.g. the policy controllers x budgets in one group
// and the fixed controllers, which no budget changes, once in another.
struct SweepGroup {
  std::string name;
  std::vector<SweepAxis> axes;
};

// Settings of `--emit-slurm`, from [sweep.slurm] (flags override them).
struct SlurmSettings {
  std::string partition;  // empty: the cluster's default
  std::string time = "01:00:00";
  int cpus_per_task = 2;
  std::string mem = "4G";
  std::string account;
  int max_parallel = 0;  // the array's %limit, 0 for none

  void Describe(ParamList& list);  // [sweep.slurm]'s keys
};

struct PlannedRun {
  int index = 0;
  std::string id;
  int seed = 0;
  std::string controller;
  std::string learner;  // train.learner of a run whose controller trains ("" when it trains none)
  std::map<std::string, std::string> axes;  // key -> value, "run.seed" included when swept
  std::string config_toml;                  // fully resolved
  RunInputs inputs;                         // the model files it reads, hashed into the id
  // Where its model.path resolves (ModelParams::folder: the folder of the file that set it, a
  // base's own for a base), handed to the run with its job, since its config_toml is read back
  // from the parts folder and no longer knows which file set what.
  std::string config_folder;
};

struct SweepPlan {
  std::string file;
  std::string name;
  std::string id;           // a hash of the runs' ids in order (once expanded)
  std::string config_toml;  // resolved base config + the [sweep] table: re-expands to the same runs
  std::vector<SweepAxis> axes;     // shared by every group, outermost
  std::vector<SweepGroup> groups;  // none: one product of the shared axes
  std::vector<int> seeds;
  SlurmSettings slurm;
  int64_t max_runs = 100000;  // [sweep] max_runs: a larger sweep is refused before expanding
  int64_t run_count = 0;      // counted from the axes, groups and seeds, not expanded
  std::vector<PlannedRun> runs;
};

// Reads the sweep file without expanding it: name, axes, groups, seeds, settings, the resolved
// base config and the number of runs. config::ConfigError naming the file and sweep.max_runs
// when the count passes it, so a million-run typo fails at once instead of filling memory; one
// naming the file for a file without a [sweep] table (in itself or a base), after the config's
// own errors; one naming the line of a sweep.name that is empty or holds '/' or a control
// character, or of a [sweep.slurm] text with a control character.
SweepPlan ReadSweep(const std::string& path, const std::vector<std::string>& sets);

// Expands the runs of a ReadSweep plan one at a time, in order (first axis outermost, seeds
// innermost), resolving and validating each; `on_run` gets each before the next is expanded, so
// a caller that does not keep them holds one run at a time. Returns the sweep id.
// config::ConfigError naming file:line:column (or the axis value) for a bad run.
std::string ExpandSweep(const SweepPlan& plan, const std::vector<std::string>& sets,
                        const std::function<void(PlannedRun&&)>& on_run);

// ReadSweep, then every run expanded into `runs`; `sets` apply to every run (after the file,
// before the axes). Every run is resolved and validated here, so bad input fails before anything
// runs: config::ConfigError naming file:line:column (or the axis value) otherwise.
SweepPlan PlanSweep(const std::string& path, const std::vector<std::string>& sets);

}  // namespace airpilot
