#include "experiments/sweep/sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "experiments/config/config_loader.h"
#include "experiments/config/controllers.h"
#include "experiments/config/toml_writer.h"
#include "experiments/sweep/run_config.h"
#include "experiments/sweep/stable_id.h"
#include "experiments/sweep/sweep_reader.h"
#include "experiments/sweep/sweep_writer.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;
using config::ConfigIssue;

// a * b, or INT64_MAX where it overflows: a count past any limit stays past it.
int64_t SaturatingProduct(int64_t a, int64_t b) {
  int64_t product;
  return __builtin_mul_overflow(a, b, &product) ? INT64_MAX : product;
}

// The runs of the sweep, from the sizes alone: the sum over groups of the product of the shared
// axes', the group's and the seeds' counts.
int64_t CountRuns(const SweepPlan& plan) {
  int64_t shared = std::max<int64_t>(1, static_cast<int64_t>(plan.seeds.size()));
  for (const SweepAxis& a : plan.axes) {
    shared = SaturatingProduct(shared, static_cast<int64_t>(a.values.size()));
  }
  if (plan.groups.empty()) return shared;
  int64_t total = 0;
  for (const SweepGroup& g : plan.groups) {
    int64_t n = shared;
    for (const SweepAxis& a : g.axes)
      n = SaturatingProduct(n, static_cast<int64_t>(a.values.size()));
    if (__builtin_add_overflow(total, n, &total)) return INT64_MAX;
  }
  return total;
}

}  // namespace

namespace {

// What the expansion carries from run to run: the file and sets resolved once, the next index,
// the ids so far (to refuse duplicates), the sweep id's hash and the model files' hashes.
struct Expansion {
  // The file (its [sweep] table left out) with the sets applied, loaded once: each run starts
  // from a copy and loads its axes. Parsing the file per run made the expansion quadratic in an
  // axis's length (the file holds every value of it).
  RunConfig base;
  config::TomlWriter toml;  // each run's resolved config, the comments made once
  int next_index = 0;
  std::set<std::string> ids;
  StableHash sweep_id;
  RunInputsCache inputs;  // the model files, read once per model path
};

// Hands the runs of one product of axes to on_run one by one (validating each), seeds innermost.
void ExpandProduct(const std::string& path, const std::vector<std::string>& sets,
                   const std::vector<SweepAxis>& axes, const std::shared_ptr<ModelCache>& models,
                   const SweepPlan& plan, Expansion& e,
                   const std::function<void(PlannedRun&&)>& on_run) {
  std::vector<size_t> pick(axes.size(), 0);
  const bool airframe_axis = std::any_of(axes.begin(), axes.end(), [](const SweepAxis& a) {
    return a.key == "model.airframe" || a.key == "model.airframe_dir";
  });
  while (true) {
    for (int seed : plan.seeds) {
      std::vector<std::string> axis_sets;
      std::map<std::string, std::string> where_of;  // "--set k=v" -> the axis value in the file
      PlannedRun run;
      for (size_t a = 0; a < axes.size(); ++a) {
        const SweepAxis& axis = axes[a];
        // TOML text: a string's quotes, spaces and escapes reach the value unchanged.
        const std::string arg = axis.key + "=" + axis.toml[pick[a]];
        axis_sets.push_back(arg);
        where_of["--set " + arg] = axis.where[pick[a]] + " (sweep axis '" + axis.key + "')";
        run.axes[axis.key] = axis.values[pick[a]];
      }
      axis_sets.push_back(fmt::format("run.seed={}", seed));
      if (plan.seeds.size() > 1) run.axes["run.seed"] = std::to_string(seed);
      RunConfig config = e.base;
      std::vector<config::Section> sections = RunSections(config, models);
      try {
        if (airframe_axis) {
          // The airframe's [px4] fill the [cascade] keys the file and sets leave: the run is
          // loaded from the file, which knows which keys those are (the base does not).
          std::vector<std::string> run_sets = sets;
          run_sets.insert(run_sets.end(), axis_sets.begin(), axis_sets.end());
          config = RunConfig();
          sections = RunSections(config, models);
          config::LoadConfig(path, run_sets, sections, {"sweep"});
        } else {
          // The base has its airframe's [px4] applied already, under the file's [cascade] keys.
          for (config::Section& s : sections) s.implied = nullptr;
          config::LoadConfigText("", path, axis_sets, sections);
        }
      } catch (const ConfigError&) {
        // A bad run: loaded again from the file itself, so that the message names the file's
        // lines, the --set flags and the axis values as written.
        std::vector<std::string> run_sets = sets;
        run_sets.insert(run_sets.end(), axis_sets.begin(), axis_sets.end());
        RunConfig again;
        std::vector<config::Section> again_sections = RunSections(again, models);
        try {
          config::LoadConfig(path, run_sets, again_sections, {"sweep"});
        } catch (const ConfigError& error) {
          std::vector<ConfigIssue> issues = error.issues();
          for (ConfigIssue& i : issues) {
            const auto it = where_of.find(i.where);
            if (it != where_of.end()) i.where = it->second;
          }
          throw ConfigError(issues);
        }
        throw;  // the base holds what the file and sets do: not reached
      }
      DeriveRunConfig(config);
      run.index = e.next_index++;
      run.seed = seed;
      run.controller = config.run.controller;
      if (FindController(config.run.controller).needs_policy) run.learner = config.train.learner;
      run.config_toml = e.toml.Write(sections);
      run.inputs = e.inputs.Of(config.env.model);
      // The folder the run's relative paths resolve from in a worker: model.path's, else that of
      // model.airframe_dir (the same file sets both, or one of them, in a sweep).
      run.config_folder = !config.env.model.folder.empty() ? config.env.model.folder
                                                           : config.env.model.airframe_folder;
      run.id = RunId(run.config_toml, run.inputs);
      if (!e.ids.insert(run.id).second) {
        throw ConfigError(path,
                          fmt::format("sweep: run {} repeats an earlier run (the same resolved "
                                      "config twice: a repeated axis value, or groups that "
                                      "overlap?)",
                                      run.index));
      }
      e.sweep_id.Add(run.id);
      on_run(std::move(run));
    }
    size_t a = axes.size();
    while (a > 0 && ++pick[a - 1] == axes[a - 1].values.size()) pick[--a] = 0;
    if (a == 0) break;
  }
}

}  // namespace

SweepPlan ReadSweep(const std::string& path, const std::vector<std::string>& sets) {
  SweepPlan plan;
  plan.file = path;
  plan.name = fs::path(path).stem().string();
  const auto chain = BaseChain(path);
  ReadSweepTables(path, chain, plan);
  // Counted before anything is expanded or even loaded: the size is the first thing a typo in an
  // axis or in the seeds gets wrong.
  plan.run_count = CountRuns(plan);
  if (plan.run_count > plan.max_runs) {
    const std::string count = plan.run_count == INT64_MAX ? "more than 9223372036854775807"
                                                          : std::to_string(plan.run_count);
    throw ConfigError(path, fmt::format("sweep: {} runs, more than sweep.max_runs = {}: sweep "
                                        "fewer values or seeds, or raise max_runs in [sweep]",
                                        count, plan.max_runs));
  }

  // The base config alone: the stored sweep config starts from it.
  RunConfig base;
  std::vector<config::Section> base_sections = RunSections(base, nullptr);
  config::LoadConfig(path, sets, base_sections, {"sweep"});
  // After the config's own errors, which name their line: a file that has no [sweep] table, in
  // itself or a base, is a run config (or nothing), not a sweep of one default run.
  if (std::none_of(chain.begin(), chain.end(),
                   [](const auto& file) { return file.second.contains("sweep"); })) {
    throw ConfigError(path,
                      "no [sweep] table (in the file or its bases): not a sweep file; give it "
                      "[sweep] with a name, seeds or axes (docs/experiments.md), or run one "
                      "config with `airpilot run FILE`");
  }
  if (plan.seeds.empty()) plan.seeds = {base.run.seed};
  plan.config_toml = config::ToToml(base_sections) + SweepTable(plan);
  return plan;
}

std::string ExpandSweep(const SweepPlan& plan, const std::vector<std::string>& sets,
                        const std::function<void(PlannedRun&&)>& on_run) {
  // For each group, the cartesian product of the shared axes and the group's, the first axis
  // outermost, seeds innermost.
  auto models = std::make_shared<ModelCache>();  // one model load for all runs
  Expansion e;
  {
    std::vector<config::Section> base_sections = RunSections(e.base, models);
    config::LoadConfig(plan.file, sets, base_sections, {"sweep"});
  }
  std::vector<SweepGroup> groups = plan.groups;
  if (groups.empty()) groups.push_back({});
  for (const SweepGroup& group : groups) {
    std::vector<SweepAxis> product = plan.axes;
    product.insert(product.end(), group.axes.begin(), group.axes.end());
    ExpandProduct(plan.file, sets, product, models, plan, e, on_run);
  }
  return e.sweep_id.Hex();
}

SweepPlan PlanSweep(const std::string& path, const std::vector<std::string>& sets) {
  SweepPlan plan = ReadSweep(path, sets);
  plan.id = ExpandSweep(plan, sets, [&](PlannedRun&& run) { plan.runs.push_back(std::move(run)); });
  return plan;
}

}  // namespace airpilot
