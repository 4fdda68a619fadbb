#include "experiments/sweep/sweep.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <set>
#include <sstream>
#include <string_view>

#include "common/errors.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/controllers.h"
#include "experiments/config/toml_parse.h"
#include "experiments/config/toml_writer.h"
#include "experiments/run/baselines.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;
using config::ConfigIssue;

std::string Where(const toml::source_region& s) {
  return fmt::format("{}:{}:{}", s.path ? *s.path : "?", s.begin.line, s.begin.column);
}
std::string Where(const toml::node& node) { return Where(node.source()); }
std::string Where(const toml::key& key) { return Where(key.source()); }

// TOML text of a value, as --set takes it (strings bare).
std::string ValueText(const toml::node& node) {
  if (const auto* s = node.as_string()) return s->get();
  std::ostringstream out;
  node.visit([&](const auto& v) { out << v; });
  return out.str();
}

// The files of the base chain, the base-most first.
std::vector<std::pair<std::string, toml::table>> BaseChain(const std::string& path) {
  std::vector<std::pair<std::string, toml::table>> chain;
  std::string file = path;
  while (true) {
    toml::table root;
    try {
      root = config::ParseToml(config::ReadConfigFile(file), file);
    } catch (const toml::parse_error& e) {
      throw ConfigError(
          fmt::format("{}:{}:{}", file, e.source().begin.line, e.source().begin.column),
          std::string(e.description()));
    }
    const toml::node* base = root.get("base");
    chain.insert(chain.begin(), {file, std::move(root)});
    // The loader reports bad bases (and a chain too deep).
    if (!base || !base->is_string() || chain.size() > config::kMaxBaseFiles) break;
    fs::path next(base->as_string()->get());
    if (next.is_relative()) next = fs::path(file).parent_path() / next;
    file = next.lexically_normal().string();
    if (!fs::is_regular_file(file)) break;
  }
  return chain;
}

// toml++ iterates keys sorted; axes keep the order they are written in (line, column).
using AxisOrder = std::vector<std::pair<std::pair<uint32_t, uint32_t>, std::string>>;

void CollectAxes(const toml::table& table, const std::string& prefix,
                 std::map<std::string, SweepAxis>& axes, AxisOrder& order) {
  for (const auto& [k, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = node.as_table()) {
      CollectAxes(*sub, key, axes, order);
      continue;
    }
    const toml::array* values = node.as_array();
    if (!values || values->empty()) {
      throw ConfigError(Where(node),
                        fmt::format("sweep axis '{}' must be a non-empty array of values", key));
    }
    SweepAxis axis;
    axis.key = key;
    for (const toml::node& v : *values) {
      axis.values.push_back(ValueText(v));
      axis.toml.push_back(config::FormatTomlNode(v));
      axis.where.push_back(Where(v));
    }
    if (!axes.count(key)) order.push_back({{k.source().begin.line, k.source().begin.column}, key});
    axes[key] = std::move(axis);
  }
}

std::vector<int> ReadSeeds(const toml::node& node) {
  std::vector<int> seeds;
  if (const auto* n = node.as_integer()) {
    if (n->get() < 1 || n->get() > 100000)
      throw ConfigError(Where(node), "sweep.seeds: a count must be in [1, 100000]");
    for (int i = 0; i < n->get(); ++i) seeds.push_back(i);
    return seeds;
  }
  const toml::array* list = node.as_array();
  if (!list || list->empty()) {
    throw ConfigError(
        Where(node),
        "sweep.seeds must be a count (10 -> seeds 0..9) or a non-empty array of seeds");
  }
  std::set<int64_t> seen;
  for (const toml::node& v : *list) {
    const auto* i = v.as_integer();
    if (!i || i->get() < 0 || i->get() > 2147483647)
      throw ConfigError(Where(v), "sweep.seeds: a seed must be an integer in [0, 2147483647]");
    if (!seen.insert(i->get()).second)
      throw ConfigError(Where(v), fmt::format("sweep.seeds: seed {} appears twice", i->get()));
    seeds.push_back(static_cast<int>(i->get()));
  }
  return seeds;
}

void ReadSlurm(const toml::table& t, SlurmSettings& s) {
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    auto text = [&](std::string& out) {
      if (!node.is_string())
        throw ConfigError(Where(node), "sweep.slurm." + key + " must be a string");
      out = node.as_string()->get();
      if (HasControlCharacter(out)) {
        throw ConfigError(Where(node), "sweep.slurm." + key +
                                           " must not hold a newline or other control character "
                                           "(it goes into an #SBATCH line of --emit-slurm)");
      }
    };
    auto number = [&](int& out, int lo, int hi) {
      const auto* i = node.as_integer();
      if (!i || i->get() < lo || i->get() > hi) {
        throw ConfigError(
            Where(node), fmt::format("sweep.slurm.{} must be an integer in [{}, {}]", key, lo, hi));
      }
      out = static_cast<int>(i->get());
    };
    if (key == "partition")
      text(s.partition);
    else if (key == "time")
      text(s.time);
    else if (key == "mem")
      text(s.mem);
    else if (key == "account")
      text(s.account);
    else if (key == "cpus_per_task")
      number(s.cpus_per_task, 1, 4096);
    else if (key == "max_parallel")
      number(s.max_parallel, 0, 1000000);
    else
      throw ConfigError(Where(k), "unknown key '" + key +
                                      "' in [sweep.slurm]; valid keys: 'partition', 'time', "
                                      "'cpus_per_task', 'mem', 'account', 'max_parallel'");
  }
}

// The [sweep] tables of the chain, later files overriding earlier ones key by key.
void ReadSweepTables(const std::vector<std::pair<std::string, toml::table>>& chain,
                     SweepPlan& plan) {
  std::map<std::string, SweepAxis> axes;
  std::vector<std::string> order;  // axes of the bases first, each file's in its own order
  std::map<std::string, SweepGroup> groups;  // a file's group replaces a base's of that name
  std::vector<std::string> group_order;      // the bases' groups first, each file's in its order
  for (const auto& [file, root] : chain) {
    AxisOrder file_order, file_groups;
    const toml::node* node = root.get("sweep");
    if (!node) continue;
    const toml::table* sweep = node->as_table();
    if (!sweep) throw ConfigError(Where(*node), "'sweep' must be a table [sweep]");
    for (const auto& [k, v] : *sweep) {
      const std::string key(k.str());
      if (key == "name") {
        if (!v.is_string()) throw ConfigError(Where(v), "sweep.name must be a string");
        plan.name = v.as_string()->get();
        // The name goes into file names, the results file and the Slurm script's lines.
        if (plan.name.empty() || plan.name.find('/') != std::string::npos ||
            HasControlCharacter(plan.name)) {
          throw ConfigError(Where(v),
                            "sweep.name must be a non-empty name without '/', newlines or other "
                            "control characters (it names the Slurm job and goes into scripts)");
        }
      } else if (key == "seeds") {
        plan.seeds = ReadSeeds(v);
      } else if (key == "max_runs") {
        const auto* n = v.as_integer();
        // At most what a run index (int) can number.
        if (!n || n->get() < 1 || n->get() > 2147483647) {
          throw ConfigError(
              Where(v), "sweep.max_runs must be an integer in [1, 2147483647] (default 100000)");
        }
        plan.max_runs = n->get();
      } else if (key == "axes") {
        if (!v.is_table()) throw ConfigError(Where(v), "sweep.axes must be a table [sweep.axes]");
        CollectAxes(*v.as_table(), "", axes, file_order);
      } else if (key == "slurm") {
        if (!v.is_table()) throw ConfigError(Where(v), "sweep.slurm must be a table [sweep.slurm]");
        ReadSlurm(*v.as_table(), plan.slurm);
      } else if (key == "groups") {
        if (!v.is_table() || v.as_table()->empty()) {
          throw ConfigError(Where(v), "sweep.groups must hold tables [sweep.groups.NAME]");
        }
        for (const auto& [g, node] : *v.as_table()) {
          const std::string name(g.str());
          if (!node.is_table()) {
            throw ConfigError(
                Where(node),
                "sweep.groups." + name + " must be a table of axes [sweep.groups." + name + "]");
          }
          std::map<std::string, SweepAxis> group_axes;
          AxisOrder axis_order;
          CollectAxes(*node.as_table(), "", group_axes, axis_order);
          std::sort(axis_order.begin(), axis_order.end());
          SweepGroup group{name, {}};
          for (auto& [at, axis_key] : axis_order) group.axes.push_back(group_axes[axis_key]);
          if (!groups.count(name)) file_groups.push_back({{node.source().begin.line, 0}, name});
          groups[name] = std::move(group);
        }
      } else {
        throw ConfigError(Where(k),
                          "unknown key '" + key +
                              "' in [sweep]; valid keys: 'name', 'seeds', 'max_runs', 'axes', "
                              "'groups', 'slurm'");
      }
    }
    std::sort(file_order.begin(), file_order.end());
    for (auto& [at, key] : file_order) order.push_back(key);
    std::sort(file_groups.begin(), file_groups.end());
    for (auto& [at, name] : file_groups) group_order.push_back(name);
  }
  for (const std::string& key : order) {
    if (key == "run.seed") {
      throw ConfigError(axes[key].where.front(),
                        "sweep over seeds with sweep.seeds, not an axis 'run.seed'");
    }
    plan.axes.push_back(axes[key]);
  }
  for (const std::string& name : group_order) {
    SweepGroup& group = groups[name];
    for (const SweepAxis& axis : group.axes) {
      if (axis.key == "run.seed") {
        throw ConfigError(axis.where.front(),
                          "sweep over seeds with sweep.seeds, not an axis 'run.seed'");
      }
      if (axes.count(axis.key)) {
        throw ConfigError(axis.where.front(),
                          fmt::format("sweep axis '{}' is in [sweep.axes] and in "
                                      "[sweep.groups.{}]: give it in one place",
                                      axis.key, name));
      }
    }
    plan.groups.push_back(std::move(group));
  }
}

// The stored [sweep] table, through the config's TOML writer: it parses, and re-expands to the
// same runs.
std::string AxisLine(const SweepAxis& a) {
  std::string values;
  for (const std::string& v : a.toml) values += (values.empty() ? "" : ", ") + v;
  return config::QuoteTomlString(a.key) + " = [" + values + "]\n";
}

std::string SweepTable(const SweepPlan& plan) {
  std::string t = "\n[sweep]\n";
  t += "name = " + config::QuoteTomlString(plan.name) + "\n";
  std::string seeds;
  for (int s : plan.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  t += "seeds = [" + seeds + "]\n";
  t += fmt::format("max_runs = {}\n\n[sweep.axes]\n", plan.max_runs);
  for (const SweepAxis& a : plan.axes) t += AxisLine(a);
  for (const SweepGroup& g : plan.groups) {
    t += "\n[sweep.groups." + config::FormatTomlKey(g.name) + "]\n";
    for (const SweepAxis& a : g.axes) t += AxisLine(a);
  }
  return t;
}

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

void StableHash::Add(const std::string& text) {
  for (unsigned char c : text) {
    h_ ^= c;
    h_ *= 1099511628211ull;
  }
}

std::string StableHash::Hex() const { return fmt::format("{:016x}", h_); }

std::string StableId(const std::string& text) {
  StableHash h;
  h.Add(text);
  return h.Hex();
}

void DeriveRunConfig(RunConfig& c) {
  c.ppo.seed = c.run.seed;
  c.env.vec_env.seed = c.run.seed;
  c.pendulum.seed = c.run.seed;
  c.baselines.tune_seed = c.run.seed;  // tuned-pid's search and training targets
  c.env.task.action_mode = FindController(c.run.controller).action_mode;
}

RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& sets,
                        std::shared_ptr<ModelCache> models, std::string& toml,
                        const std::string& relative_to) {
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config, std::move(models));
  config::LoadConfig(path, sets, sections, {"sweep"}, {}, relative_to);
  DeriveRunConfig(config);
  toml = config::ToToml(sections);
  return config;
}

RunConfig LoadResolvedRunConfig(const std::string& toml, const std::string& source,
                                std::shared_ptr<ModelCache> models) {
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config, std::move(models));
  config::LoadConfigText(toml, source, {}, sections);
  return config;
}

bool HasControlCharacter(std::string_view text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

std::pair<int, int> ParseShard(const std::string& text) {
  // Digits only, read whole into 64 bits (from_chars reports what does not fit), then range
  // checked: sscanf's %d wrapped 4294967298 to 2.
  const auto bad = [&text](const std::string& why) {
    return BadInputError("--shard '" + text + "': " + why +
                         "; expected i/N with 0 <= i < N <= 2147483647, e.g. 0/4");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad("no '/'");
  auto number = [&](std::string_view digits, const char* what) {
    if (digits.empty() ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      throw bad(std::string(what) + " is not a non-negative integer");
    }
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec != std::errc() || end != digits.data() + digits.size() || v > 2147483647)
      throw bad(std::string(what) + " is past 2147483647");
    return v;
  };
  const std::string_view all(text);
  const int64_t i = number(all.substr(0, slash), "i");
  const int64_t n = number(all.substr(slash + 1), "N");
  if (n < 1) throw bad("N must be at least 1");
  if (i >= n) throw bad("i must be below N");
  return {static_cast<int>(i), static_cast<int>(n)};
}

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
        config::LoadConfigText("", path, axis_sets, sections);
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
      run.config_toml = e.toml.Write(sections);
      run.inputs = e.inputs.Of(config.env.model.path, config.env.model.folder);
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
  ReadSweepTables(chain, plan);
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
