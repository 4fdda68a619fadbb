#include "experiments/sweep/sweep_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "experiments/config/config_loader.h"
#include "experiments/config/toml_parse.h"
#include "experiments/config/toml_writer.h"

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

}  // namespace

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

bool HasControlCharacter(std::string_view text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

}  // namespace airpilot
