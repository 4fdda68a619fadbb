#include "experiments/config/config_loader.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "experiments/config/edit_distance.h"
#include "experiments/config/param_reader.h"
#include "experiments/config/param_snapshot.h"
#include "experiments/config/set_argument.h"
#include "experiments/config/toml_parse.h"

namespace airpilot::config {
namespace {

std::string Join(const std::vector<std::string>& items, const std::string& wrap_left,
                 const std::string& wrap_right) {
  std::string text;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) text += ", ";
    text += wrap_left + items[i] + wrap_right;
  }
  return text;
}

// "; did you mean 'A', 'B'?" when something is close, else "; valid keys: 'A', 'B', 'C'".
std::string Suggest(const std::string& name, const std::vector<std::string>& valid,
                    const std::string& what, const std::string& left, const std::string& right) {
  const std::vector<std::string> close = ClosestMatches(name, valid);
  if (!close.empty()) return fmt::format("; did you mean {}?", Join(close, left, right));
  if (valid.empty()) return fmt::format("; there are no {}", what);
  return fmt::format("; valid {}: {}", what, Join(valid, left, right));
}

// The text of a config file, through the one checked open (a folder, a device or a FIFO is
// refused without reading it): BadInputError for that or a huge file, std::runtime_error
// for one that cannot be read; each message names the path.
std::string ReadConfigBytes(const std::string& path) {
  // A config is a few kB; a huge file is a mistake, not to be read whole into memory.
  constexpr uintmax_t kMaxConfigBytes = 16u << 20;
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec) &&
      std::filesystem::file_size(path, ec) > kMaxConfigBytes) {
    throw BadInputError(path + " is larger than 16 MB, not a config");
  }
  return ReadFileBytes(path);
}

// A file issue keeps its position so that issues can be reported in file order: toml++ tables
// iterate in key order, not in the order the user wrote them.
struct FileIssue {
  int file = 0;  // files in the order they were loaded (bases first)
  toml::source_position at;
  ConfigIssue issue;
};

// Sections by name + the TOML text + the --set list -> values written, origins remembered,
// issues collected; one instance per load.
class Loader {
 public:
  Loader(std::vector<Section>& sections, std::string source_name, const std::string& relative_to)
      : sections_(sections),
        source_name_(std::move(source_name)),
        top_folder_(relative_to.empty() ? FolderOfFile(source_name_) : relative_to) {
    for (Section& s : sections_) {
      if (!by_name_.emplace(s.name, &s).second) {
        throw std::logic_error("config: two sections named '" + s.name + "'");
      }
      std::set<std::string> keys;
      for (const Param& p : s.params.params()) {
        if (!keys.insert(p.name).second) {
          throw std::logic_error("config: two keys named '" + p.name + "' in [" + s.name + "]");
        }
      }
      for (const TomlParam& p : s.toml_params) {
        if (!keys.insert(p.name).second) {
          throw std::logic_error("config: two keys named '" + p.name + "' in [" + s.name + "]");
        }
      }
    }
  }

  // Loads one file or text; a top-level `base = "other.toml"` (relative to the file naming it)
  // is loaded first, so a file is its base plus overrides; tables in skip_tables are left to
  // their own readers (the sweep's [sweep], say).
  void LoadText(std::string_view text, const std::string& source_name,
                const std::set<std::string>& skip_tables) {
    toml::table root;
    try {
      root = ParseToml(text, source_name);
    } catch (const toml::parse_error& e) {
      throw ConfigError(Where(e.source()), std::string(e.description()));
    }
    if (const toml::node* base = root.get("base")) LoadBase(*base, source_name, skip_tables);
    LoadTable(root, "", skip_tables);
    ++file_sequence_;
  }

  void SortFileIssues() {
    std::stable_sort(file_issues_.begin(), file_issues_.end(), [](const auto& a, const auto& b) {
      return std::tie(a.file, a.at.line, a.at.column) < std::tie(b.file, b.at.line, b.at.column);
    });
    for (FileIssue& f : file_issues_) issues_.push_back(std::move(f.issue));
    file_issues_.clear();
  }

  // One override; where names it in messages ("--set k=v", or the flag that stands for it). A
  // flag standing for several keys is reported once: its later overrides are skipped after one
  // fails.
  void ApplySet(const std::string& arg, const std::string& where) {
    if (failed_.count(where)) return;
    const size_t issues_before = issues_.size();
    ApplyOne(arg, where);
    if (issues_.size() > issues_before) failed_.insert(where);
  }

  void ApplyOne(const std::string& arg, const std::string& where) {
    SetArgument set;
    try {
      set = SplitSetArgument(arg);
    } catch (const ConfigError& e) {
      for (const ConfigIssue& issue : e.issues()) issues_.push_back({where, issue.message});
      return;
    }
    const Section* section = FindSection(set.section);
    if (!section) {
      std::vector<std::string> names;
      for (const Section& s : sections_) names.push_back(s.name);
      issues_.push_back({where, fmt::format("unknown section '{}'{}", set.section,
                                            Suggest(set.section, names, "sections", "'", "'"))});
      return;
    }
    const Param* param = FindParam(*section, set.key);
    if (!param && FindTomlParam(*section, set.key)) {
      issues_.push_back({where, fmt::format("{}.{}: is set in the config file only, not with --set",
                                            section->name, set.key)});
      return;
    }
    if (!param) {
      issues_.push_back(
          {where, fmt::format("unknown key '{}' in [{}]{}", set.key, section->name,
                              Suggest(set.key, ParamNames(*section), "keys", "'", "'"))});
      return;
    }
    const std::string qualified = section->name + "." + param->name;
    std::string error;
    const std::optional<toml::table> value = ParseSetValue(*param, set.value, &error);
    if (!value) {
      issues_.push_back({where, qualified + ": " + error});
      return;
    }
    if (auto e = ReadParam(*param, *value->get("v"))) {
      issues_.push_back({where, qualified + e->key_suffix + ": " + e->message});
      return;
    }
    if (section->check) {
      if (const std::optional<std::string> bad = section->check(*param)) {
        issues_.push_back({where, qualified + ": " + *bad});
        return;
      }
    }
    SetOrigin(qualified, where);
    if (param->folder) *param->folder = top_folder_;  // a --set is the top file's
  }

  // The sections' implied values (Section::implied) for the keys no input set, once every input
  // is in and passed its own checks.
  void ApplyImplied() {
    if (!issues_.empty()) return;
    for (const Section& s : sections_) {
      if (!s.implied) continue;
      std::vector<ImpliedSet> implied;
      try {
        implied = s.implied();
      } catch (const BadInputError& e) {
        const std::string qualified = s.name + "." + s.implied_key;
        issues_.push_back({Blame(s, qualified, s.implied_related), qualified + ": " + e.what()});
        continue;
      }
      for (const ImpliedSet& set : implied) {
        const std::string key = set.arg.substr(0, set.arg.find('='));
        if (origin_.count(key)) continue;
        ApplySet(set.arg, set.where);
      }
    }
  }

  // Cross-field checks only make sense on values that all passed their own checks; a rejected
  // value would leave its default in place and could raise confusing follow-up errors.
  void Validate() {
    if (!issues_.empty()) return;
    for (const Section& s : sections_) {
      if (!s.validate) continue;
      for (const ParamError& e : s.validate()) {
        std::string key = e.key;
        if (key.rfind(s.name + ".", 0) == 0) key = key.substr(s.name.size() + 1);
        const std::string qualified = key.empty() ? s.name : s.name + "." + key;
        issues_.push_back({Blame(s, qualified, e.related), qualified + ": " + e.message});
      }
    }
  }

  const std::vector<ConfigIssue>& issues() const { return issues_; }

 private:
  struct Origin {
    std::string where;
    int sequence = 0;  // the order of the inputs: a later one overrode an earlier one
  };

  void SetOrigin(const std::string& qualified, const std::string& where) {
    origin_[qualified] = {where, ++origin_sequence_};
  }

  // The input that last set the key or one of the keys its check compared it with: the one that
  // made the values disagree ("--set task.episode_steps=10" for settle_steps >= episode_steps).
  std::string Blame(const Section& section, const std::string& qualified,
                    const std::vector<std::string>& related) const {
    const Origin* latest = nullptr;
    auto consider = [&](const std::string& key) {
      const auto it = origin_.find(key);
      if (it != origin_.end() && (!latest || it->second.sequence > latest->sequence)) {
        latest = &it->second;
      }
    };
    consider(qualified);
    for (const std::string& r : related) {
      consider(r);
      if (r.find('.') == std::string::npos) consider(section.name + "." + r);
    }
    return latest ? latest->where : "(default)";
  }

  std::string Where(const toml::source_region& at) const {
    const std::string& file = at.path ? *at.path : source_name_;
    return fmt::format("{}:{}:{}", file, at.begin.line, at.begin.column);
  }

  void AddFileIssue(const toml::source_region& region, std::string message) {
    file_issues_.push_back({file_sequence_, region.begin, {Where(region), std::move(message)}});
  }

  void LoadBase(const toml::node& node, const std::string& source_name,
                const std::set<std::string>& skip_tables) {
    const std::string where = Where(node.source());
    const std::optional<std::string> name = node.value<std::string>();
    if (!name) throw ConfigError(where, "base must be a file name (a string)");
    namespace fs = std::filesystem;
    fs::path path(*name);
    if (path.is_relative()) path = fs::path(source_name).parent_path() / path;
    const std::string file = path.lexically_normal().string();
    if (chain_.empty()) chain_.push_back({source_name, Identity(source_name)});  // the first file
    const std::string id = Identity(file);
    const auto seen =
        std::find_if(chain_.begin(), chain_.end(), [&](const ChainFile& f) { return f.id == id; });
    if (seen != chain_.end()) {
      std::string cycle;
      for (auto f = seen; f != chain_.end(); ++f) cycle += f->file + " -> ";
      throw ConfigError(where,
                        fmt::format("base '{}' makes a cycle of bases: {}{}", *name, cycle, file));
    }
    if (chain_.size() >= static_cast<size_t>(kMaxBaseFiles)) {
      throw ConfigError(where, fmt::format("base '{}': the chain of bases is too deep (more than "
                                           "{} files, counting the first)",
                                           *name, kMaxBaseFiles));
    }
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      throw ConfigError(where, "base '" + *name + "': no such file (" + file + ")");
    }
    std::string text;
    try {
      text = ReadConfigBytes(file);
    } catch (const std::exception& e) {  // a folder, a device, a huge or an unreadable file
      throw ConfigError(where, "base '" + *name + "': " + e.what());
    }
    chain_.push_back({file, id});
    LoadText(text, file, skip_tables);
    chain_.pop_back();
  }

  // The folder a path named in `file` resolves against: "" when it is no file ("(defaults)", a
  // name standing for stored text), so that only the working and data folders are tried.
  static std::string FolderOfFile(const std::string& file) {
    std::error_code ec;
    if (file.empty() || !std::filesystem::is_regular_file(file, ec)) return "";
    return std::filesystem::absolute(file, ec).parent_path().lexically_normal().string();
  }

  // The same file under two spellings ("a.toml", "./sub/../a.toml", a link) is one file.
  static std::string Identity(const std::string& file) {
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(file, ec);
    return ec ? std::filesystem::path(file).lexically_normal().string() : canonical.string();
  }

  Section* FindSection(const std::string& name) const {
    const auto it = by_name_.find(name);
    return it == by_name_.end() ? nullptr : it->second;
  }

  static const Param* FindParam(const Section& section, const std::string& key) {
    for (const Param& p : section.params.params()) {
      if (p.name == key) return &p;
    }
    return nullptr;
  }

  static const TomlParam* FindTomlParam(const Section& section, const std::string& key) {
    for (const TomlParam& p : section.toml_params) {
      if (p.name == key) return &p;
    }
    return nullptr;
  }

  static std::vector<std::string> ParamNames(const Section& section) {
    std::vector<std::string> names;
    for (const Param& p : section.params.params()) names.push_back(p.name);
    for (const TomlParam& p : section.toml_params) names.push_back(p.name);
    return names;
  }

  // The table names directly below path that lead to a section: "ppo" below the root for the
  // section "ppo"; "a" below the root and "b" below "a" for a nested section "a.b".
  std::vector<std::string> ChildTables(const std::string& path) const {
    const std::string prefix = path.empty() ? "" : path + ".";
    std::vector<std::string> children;
    for (const Section& s : sections_) {
      if (s.name.rfind(prefix, 0) != 0 || s.name.size() == prefix.size()) continue;
      const std::string rest = s.name.substr(prefix.size());
      const std::string child = rest.substr(0, rest.find('.'));
      if (std::find(children.begin(), children.end(), child) == children.end()) {
        children.push_back(child);
      }
    }
    return children;
  }

  void LoadTable(const toml::table& table, const std::string& path,
                 const std::set<std::string>& skip_tables) {
    const Section* section = FindSection(path);
    const std::vector<std::string> child_tables = ChildTables(path);
    for (const auto& [toml_key, node] : table) {
      const std::string key(toml_key.str());
      if (path.empty() && (key == "base" || skip_tables.count(key))) continue;
      const std::string full = path.empty() ? key : path + "." + key;
      if (section) {
        if (const Param* param = FindParam(*section, key)) {
          if (auto e = ReadParam(*param, node)) {
            AddFileIssue(e->region, full + e->key_suffix + ": " + e->message);
          } else if (std::optional<std::string> bad =
                         section->check ? section->check(*param) : std::nullopt) {
            AddFileIssue(node.source(), full + ": " + *bad);
          } else {
            SetOrigin(full, Where(toml_key.source()));
            if (param->folder) {
              const auto& file = toml_key.source().path;
              *param->folder = !file || *file == source_name_ ? top_folder_ : FolderOfFile(*file);
            }
          }
          continue;
        }
        if (const TomlParam* param = FindTomlParam(*section, key)) {
          if (auto e = param->read(node)) {
            AddFileIssue(e->region, full + e->key_suffix + ": " + e->message);
          } else {
            SetOrigin(full, Where(toml_key.source()));
          }
          continue;
        }
      }
      if (std::find(child_tables.begin(), child_tables.end(), key) != child_tables.end()) {
        if (const toml::table* sub = node.as_table()) {
          LoadTable(*sub, full, skip_tables);
        } else {
          AddFileIssue(node.source(), fmt::format("'{}' must be a table [{}], got {}", full, full,
                                                  DescribeNode(node)));
        }
        continue;
      }
      AddFileIssue(toml_key.source(), UnknownMessage(section, path, key, node, child_tables));
    }
  }

  std::string UnknownMessage(const Section* section, const std::string& path,
                             const std::string& key, const toml::node& node,
                             const std::vector<std::string>& child_tables) const {
    const std::string full = path.empty() ? key : path + "." + key;
    const std::string prefix = path.empty() ? "" : path + ".";
    if (node.is_table()) {
      // A key read by its owner may hold a table ([sweep.axes]): a table's name may mean it.
      std::vector<std::string> tables = child_tables;
      if (section) {
        for (const TomlParam& p : section->toml_params) tables.push_back(p.name);
      }
      return fmt::format("unknown table [{}]{}", full,
                         Suggest(key, tables, TablesWhat(path), "[" + prefix, "]"));
    }
    if (section) {
      return fmt::format("unknown key '{}' in [{}]{}", key, path,
                         Suggest(key, ParamNames(*section), "keys", "'", "'"));
    }
    // A parameter written outside its table is a common slip; say where it belongs.
    std::vector<std::string> owners;
    for (const Section& s : sections_) {
      if (FindParam(s, key)) owners.push_back(s.name);
    }
    if (!owners.empty()) {
      return fmt::format("unknown key '{}' outside any section; it belongs in {}", full,
                         Join(owners, "[", "]"));
    }
    return fmt::format("unknown key '{}' outside any section{}", full,
                       Suggest(key, child_tables, TablesWhat(path), "[" + prefix, "]"));
  }

  static std::string TablesWhat(const std::string& path) {
    return path.empty() ? "tables" : "tables under [" + path + "]";
  }

  std::vector<Section>& sections_;
  std::string source_name_;
  std::map<std::string, Section*> by_name_;
  std::string top_folder_;                // for paths set by the top file or a --set
  std::map<std::string, Origin> origin_;  // "section.key" -> where it was last set
  int origin_sequence_ = 0;
  std::set<std::string> failed_;  // the wheres of overrides that failed
  std::vector<FileIssue> file_issues_;
  int file_sequence_ = 0;
  struct ChainFile {
    std::string file;  // as messages name it
    std::string id;    // Identity(file)
  };
  std::vector<ChainFile> chain_;  // the files being loaded, the first one first, for cycles
  std::vector<ConfigIssue> issues_;
};

}  // namespace

void LoadConfigText(std::string_view toml_text, const std::string& source_name,
                    const std::vector<std::string>& sets, std::vector<Section>& sections,
                    const std::set<std::string>& skip_tables, const std::vector<Override>& flags,
                    const std::string& relative_to) {
  Loader loader(sections, source_name, relative_to);
  const ParamSnapshot before(sections);
  try {
    loader.LoadText(toml_text, source_name, skip_tables);
  } catch (const ConfigError&) {
    before.Restore();
    throw;
  }
  loader.SortFileIssues();
  for (const std::string& arg : sets) loader.ApplySet(arg, SetWhere(arg));
  for (const Override& flag : flags) loader.ApplySet(flag.arg, flag.where);
  loader.ApplyImplied();
  loader.Validate();
  if (!loader.issues().empty()) {
    before.Restore();
    throw ConfigError(loader.issues());
  }
}

std::string ReadConfigFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw ConfigError(path, "cannot read config file: no such file");
  }
  try {
    return ReadConfigBytes(path);
  } catch (const std::exception& e) {
    throw ConfigError(path, std::string("cannot read config file: ") + e.what());
  }
}

void LoadConfig(const std::string& path, const std::vector<std::string>& sets,
                std::vector<Section>& sections, const std::set<std::string>& skip_tables,
                const std::vector<Override>& flags, const std::string& relative_to) {
  if (path.empty()) {
    LoadConfigText("", "(defaults)", sets, sections, skip_tables, flags, relative_to);
    return;
  }
  LoadConfigText(ReadConfigFile(path), path, sets, sections, skip_tables, flags, relative_to);
}

}  // namespace airpilot::config
