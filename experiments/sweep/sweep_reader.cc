#include "experiments/sweep/sweep_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "experiments/config/config_loader.h"
#include "experiments/config/param_format.h"
#include "experiments/config/param_reader.h"
#include "experiments/config/section.h"
#include "experiments/config/toml_parse.h"
#include "experiments/config/toml_writer.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;

std::string Where(const toml::source_region& s) {
  return fmt::format("{}:{}:{}", s.path ? *s.path : "?", s.begin.line, s.begin.column);
}
std::string Where(const toml::node& node) { return Where(node.source()); }

// TOML text of a value, as --set takes it (strings bare).
std::string ValueText(const toml::node& node) {
  if (const auto* s = node.as_string()) return s->get();
  std::ostringstream out;
  node.visit([&](const auto& v) { out << v; });
  return out.str();
}

}  // namespace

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

namespace {

using config::TomlParam;
using config::ValueError;

// toml++ iterates keys sorted; axes keep the order they are written in (line, column).
using AxisOrder = std::vector<std::pair<std::pair<uint32_t, uint32_t>, std::string>>;

ValueError Refuse(const toml::node& node, std::string message) {
  return {"", std::move(message), node.source()};
}

// The axes of one table ([sweep.axes] or [sweep.groups.NAME]), keys as "section.key" (nested
// tables joined with dots), each value kept as --set takes it, as TOML text and where it is.
std::optional<ValueError> CollectAxes(const toml::table& table, const std::string& prefix,
                                      std::map<std::string, SweepAxis>& axes, AxisOrder& order) {
  for (const auto& [k, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = node.as_table()) {
      if (auto e = CollectAxes(*sub, key, axes, order)) return e;
      continue;
    }
    const toml::array* values = node.as_array();
    if (!values || values->empty()) {
      return Refuse(node, fmt::format("axis '{}' must be a non-empty array of values, got {}", key,
                                      config::DescribeNode(node)));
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
  return std::nullopt;
}

// sweep.seeds: a count (10 -> seeds 0..9) or a list of distinct seeds.
std::optional<ValueError> ReadSeeds(const toml::node& node, std::vector<int>& seeds) {
  std::vector<int> read;
  if (const auto* n = node.as_integer()) {
    if (n->get() < 1 || n->get() > 100000) return Refuse(node, "a count must be in [1, 100000]");
    for (int i = 0; i < n->get(); ++i) read.push_back(i);
    seeds = std::move(read);
    return std::nullopt;
  }
  const toml::array* list = node.as_array();
  if (!list || list->empty()) {
    return Refuse(node, "must be a count (10 -> seeds 0..9) or a non-empty array of seeds, got " +
                            config::DescribeNode(node));
  }
  std::set<int64_t> seen;
  for (const toml::node& v : *list) {
    const auto* i = v.as_integer();
    if (!i || i->get() < 0 || i->get() > 2147483647)
      return Refuse(v, "a seed must be an integer in [0, 2147483647]");
    if (!seen.insert(i->get()).second)
      return Refuse(v, fmt::format("seed {} appears twice", i->get()));
    read.push_back(static_cast<int>(i->get()));
  }
  seeds = std::move(read);
  return std::nullopt;
}

// The [sweep] tables of a chain of files as two sections of the config schema, [sweep] and
// [sweep.slurm]: the loader checks types, ranges and unknown keys ("did you mean") and names
// file:line:column; the axes, groups and seeds, whose values no typed kind describes, are
// TomlParams read here, file by file (bases first), each file's in the order it is written.
class SweepSchema {
 public:
  explicit SweepSchema(SweepPlan& plan) : plan_(plan), max_runs_(static_cast<int>(plan.max_runs)) {}

  std::vector<config::Section> Sections() {
    config::Section sweep;
    sweep.name = "sweep";
    sweep.params.Add("name", plan_.name,
                     "the sweep's name (default: the file's stem): its results file, the Slurm "
                     "job and its scripts are named after it");
    sweep.params.Add("max_runs", max_runs_, "", 1, 2147483647,
                     "a sweep of more runs is refused before it is expanded");
    sweep.check = [](const Param& p) -> std::optional<std::string> {
      if (p.name != "name") return std::nullopt;
      const std::string& name = *static_cast<const std::string*>(p.ptr);
      // The name goes into file names, the results file and the Slurm script's lines.
      if (name.empty() || name.find('/') != std::string::npos || HasControlCharacter(name)) {
        return "must be a non-empty name without '/', newlines or other control characters (it "
               "names the Slurm job and goes into scripts)";
      }
      return std::nullopt;
    };
    sweep.toml_params.push_back(
        {"seeds", "a count (10 -> seeds 0..9) or an array of seeds; innermost",
         [this](const toml::node& node) { return ReadSeeds(node, plan_.seeds); }});
    sweep.toml_params.push_back({"axes", "[sweep.axes]: \"section.key\" = [values...]",
                                 [this](const toml::node& node) { return ReadAxes(node); }});
    sweep.toml_params.push_back({"groups", "[sweep.groups.NAME]: axes of that group's runs only",
                                 [this](const toml::node& node) { return ReadGroups(node); }});
    config::Section slurm;
    slurm.name = "sweep.slurm";
    plan_.slurm.Describe(slurm.params);
    slurm.check = [](const Param& p) -> std::optional<std::string> {
      if (p.kind == ParamKind::kString &&
          HasControlCharacter(*static_cast<const std::string*>(p.ptr))) {
        return "must not hold a newline or other control character (it goes into an #SBATCH "
               "line of --emit-slurm)";
      }
      return std::nullopt;
    };
    std::vector<config::Section> sections;
    sections.push_back(std::move(sweep));
    sections.push_back(std::move(slurm));
    return sections;
  }

  // After the load: the axes and groups in order, checked against each other.
  void Finish() {
    plan_.max_runs = max_runs_;
    for (const std::string& key : order_) {
      if (key == "run.seed") {
        throw ConfigError(axes_[key].where.front(),
                          "sweep over seeds with sweep.seeds, not an axis 'run.seed'");
      }
      plan_.axes.push_back(axes_[key]);
    }
    for (const std::string& name : group_order_) {
      SweepGroup& group = groups_[name];
      for (const SweepAxis& axis : group.axes) {
        if (axis.key == "run.seed") {
          throw ConfigError(axis.where.front(),
                            "sweep over seeds with sweep.seeds, not an axis 'run.seed'");
        }
        if (axes_.count(axis.key)) {
          throw ConfigError(axis.where.front(),
                            fmt::format("sweep axis '{}' is in [sweep.axes] and in "
                                        "[sweep.groups.{}]: give it in one place",
                                        axis.key, name));
        }
      }
      plan_.groups.push_back(std::move(group));
    }
  }

 private:
  // One file's [sweep.axes]: its axes override the bases' key by key; new ones come after.
  std::optional<ValueError> ReadAxes(const toml::node& node) {
    const toml::table* table = node.as_table();
    if (!table)
      return Refuse(node, "must be a table [sweep.axes], got " + config::DescribeNode(node));
    AxisOrder file_order;
    if (auto e = CollectAxes(*table, "", axes_, file_order)) return e;
    std::sort(file_order.begin(), file_order.end());
    for (auto& [at, key] : file_order) order_.push_back(key);
    return std::nullopt;
  }

  // One file's [sweep.groups.NAME] tables: a group replaces a base's group of its name.
  std::optional<ValueError> ReadGroups(const toml::node& node) {
    const toml::table* table = node.as_table();
    if (!table || table->empty()) {
      return Refuse(node,
                    "must hold tables [sweep.groups.NAME], got " + config::DescribeNode(node));
    }
    AxisOrder file_groups;
    for (const auto& [g, group_node] : *table) {
      const std::string name(g.str());
      if (!group_node.is_table()) {
        return ValueError{"." + config::FormatTomlKey(name),
                          "must be a table of axes [sweep.groups." + name + "], got " +
                              config::DescribeNode(group_node),
                          group_node.source()};
      }
      std::map<std::string, SweepAxis> group_axes;
      AxisOrder axis_order;
      if (auto e = CollectAxes(*group_node.as_table(), "", group_axes, axis_order)) return e;
      std::sort(axis_order.begin(), axis_order.end());
      SweepGroup group{name, {}};
      for (auto& [at, axis_key] : axis_order) group.axes.push_back(group_axes[axis_key]);
      if (!groups_.count(name)) file_groups.push_back({{group_node.source().begin.line, 0}, name});
      groups_[name] = std::move(group);
    }
    std::sort(file_groups.begin(), file_groups.end());
    for (auto& [at, name] : file_groups) group_order_.push_back(name);
    return std::nullopt;
  }

  SweepPlan& plan_;
  int max_runs_;
  std::map<std::string, SweepAxis> axes_;
  std::vector<std::string> order_;  // axes of the bases first, each file's in its own order
  std::map<std::string, SweepGroup> groups_;  // a file's group replaces a base's of that name
  std::vector<std::string> group_order_;      // the bases' groups first, each file's in its order
};

}  // namespace

void SlurmSettings::Describe(ParamList& list) {
  list.Add("partition", partition, "the partition (empty: the cluster's default)");
  list.Add("time", time, "each array task's time limit, as sbatch takes it");
  list.Add("cpus_per_task", cpus_per_task, "", 1, 4096, "CPUs of each array task");
  list.Add("mem", mem, "each array task's memory, as sbatch takes it");
  list.Add("account", account, "the account to charge (empty: the default)");
  list.Add("max_parallel", max_parallel, "", 0, 1000000,
           "the most array tasks at once (the array's %limit; 0: no limit)");
}

void ReadSweepTables(const std::string& path,
                     const std::vector<std::pair<std::string, toml::table>>& chain,
                     SweepPlan& plan) {
  SweepSchema schema(plan);
  std::vector<config::Section> sections = schema.Sections();
  // Every other top-level table is the run config's, which its own load checks.
  std::set<std::string> others;
  for (const auto& [file, root] : chain) {
    for (const auto& [key, node] : root) {
      if (key.str() != "sweep") others.insert(std::string(key.str()));
    }
  }
  config::LoadConfig(path, {}, sections, others);
  schema.Finish();
}

bool HasControlCharacter(std::string_view text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

}  // namespace airpilot
