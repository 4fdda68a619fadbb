#include "experiments/results/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string_view>

#include "common/errors.h"
#include "experiments/hdf5/h5.h"
#include "experiments/results/json_writer.h"
#include "experiments/results/record_fields.h"
#include "experiments/results/results_file.h"

namespace airpilot {
namespace {

constexpr const char* kController = "run.controller";

// The paper's claims (abstract and section V): AirPilot against each comparator.
struct Claim {
  const char* metric;
  const char* versus;
  double paper_pct;
};
constexpr Claim kClaims[] = {
    {"nav_error_m", "px4-default", -90.0},      {"effective_speed_mps", "steady-state", 21.0},
    {"settling_time_s", "steady-state", -17.0}, {"overshoot_m", "steady-state", -16.0},
    {"effective_speed_mps", "tuned-pid", 21.0}, {"settling_time_s", "tuned-pid", -17.0},
    {"overshoot_m", "tuned-pid", -16.0},
};

std::string Cell(const stats::MeanCi& m, int precision) {
  if (m.n == 0) return "n/a";
  if (!std::isfinite(m.ci95)) return fmt::format("{:.{}f}", m.mean, precision);
  return fmt::format("{:.{}f} ± {:.{}f}", m.mean, precision, m.ci95, precision);
}

int PrecisionOf(const std::string& metric) {
  const Field<EvaluationSummary>* f = FindField(SummaryFields(), metric);
  return f && f->precision >= 0 ? f->precision : 3;
}

std::string Context(const std::map<std::string, std::string>& context) {
  std::string text;
  for (const auto& [k, v] : context) text += (text.empty() ? "" : ", ") + k + "=" + v;
  return text.empty() ? "all" : text;
}

// The complete runs, with the controller as one of their keys and the seed not (seeds are what a
// group averages over); complete and failed runs counted into `report`.
std::vector<RunRecord> ReadCompleteRuns(const h5::Group& root, Report& report) {
  std::vector<RunRecord> runs;
  const h5::Group run_groups = root.OpenGroup("runs");
  for (const std::string& id : RunIds(root)) {
    RunRecord r = ReadRun(run_groups.OpenGroup(id), /*with_data=*/false);
    if (r.status != RunStatus::kComplete) {
      ++report.runs_failed;
      continue;
    }
    ++report.runs_complete;
    r.axes[kController] = r.controller;
    r.axes.erase("run.seed");
    runs.push_back(std::move(r));
  }
  return runs;
}

// Every key some run has, run.controller first and the rest sorted, so that a table's columns do
// not depend on which run came first.
std::vector<std::string> GroupKeyNames(const std::vector<RunRecord>& runs) {
  std::set<std::string> key_set = {kController};
  for (const RunRecord& r : runs) {
    for (const auto& [k, v] : r.axes) key_set.insert(k);
  }
  std::vector<std::string> names = {kController};
  for (const std::string& k : key_set) {
    if (k != kController) names.push_back(k);
  }
  return names;
}

// Key name -> value ("" where a run lacks the key).
using GroupKeys = std::map<std::string, std::string>;

struct RunGroup {
  GroupKeys keys;
  std::vector<const RunRecord*> runs;  // in sweep order
};

// Runs grouped by their values of `key_names`, the groups in the order their first run appears in
// the sweep.
std::vector<RunGroup> GroupRuns(const std::vector<RunRecord>& runs,
                                const std::vector<std::string>& key_names) {
  std::vector<RunGroup> groups;
  std::map<GroupKeys, size_t> index;
  for (const RunRecord& r : runs) {
    GroupKeys keys;
    for (const std::string& k : key_names) {
      const auto it = r.axes.find(k);
      keys[k] = it == r.axes.end() ? "" : it->second;
    }
    const auto [it, added] = index.emplace(keys, groups.size());
    if (added) groups.push_back({std::move(keys), {}});
    groups[it->second].runs.push_back(&r);
  }
  return groups;
}

// Mean and 95 % CI over the group's runs (its seeds) of every summary metric but the leg count.
GroupStats StatsOf(const RunGroup& group) {
  GroupStats g;
  g.keys = group.keys;
  for (const auto& field : SummaryFields()) {
    if (field.name == "legs") continue;
    std::vector<double> values;
    for (const RunRecord* r : group.runs) values.push_back(field.get(r->evaluation.summary));
    g.metrics.emplace_back(field.name, stats::MeanWithCi95(values));
  }
  return g;
}

// Each paper claim for each airpilot group that has its comparator's group with the same other
// keys: the change of the mean beside the paper's.
std::vector<Comparison> PaperComparisons(const std::vector<GroupStats>& groups) {
  std::vector<Comparison> comparisons;
  for (const GroupStats& g : groups) {
    if (g.keys.at(kController) != "airpilot") continue;
    for (const Claim& claim : kClaims) {
      GroupKeys want = g.keys;
      want[kController] = claim.versus;
      const auto other = std::find_if(groups.begin(), groups.end(),
                                      [&](const GroupStats& o) { return o.keys == want; });
      if (other == groups.end()) continue;
      const stats::MeanCi* a = g.Find(claim.metric);
      const stats::MeanCi* b = other->Find(claim.metric);
      Comparison c;
      c.metric = claim.metric;
      c.versus = claim.versus;
      c.context = g.keys;
      c.context.erase(kController);
      c.ours = a->mean;
      c.theirs = b->mean;
      c.change_pct = 100.0 * (a->mean - b->mean) / b->mean;
      c.paper_pct = claim.paper_pct;
      c.n_ours = a->n;
      c.n_theirs = b->n;
      comparisons.push_back(c);
    }
  }
  return comparisons;
}

}  // namespace

const stats::MeanCi* GroupStats::Find(const std::string& metric) const {
  for (const auto& [name, m] : metrics) {
    if (name == metric) return &m;
  }
  return nullptr;
}

Report BuildReport(const std::string& path) { return BuildReport(std::vector<std::string>{path}); }

Report BuildReport(const std::vector<std::string>& paths) {
  Report report;
  std::vector<RunRecord> runs;
  for (const std::string& path : paths) {
    if (!std::filesystem::exists(path)) throw BadInputError(path + ": no such file");
    h5::File f = h5::File::OpenReadOnly(path);
    const h5::Group root = f.root();
    const ResultsHeader header = ReadHeader(root);
    const bool first = report.file.empty();
    report.file += (first ? "" : " + ") + path;
    report.sweep_name += (first ? "" : " + ") + header.sweep_name;
    report.sweep_id += (first ? "" : " + ") + header.sweep_id;
    report.runs_planned += header.runs_planned;
    // Runs of several files side by side (a sweep's simulations beside `airpilot fly` flights,
    // which carry a `source` key of their own), grouped as the runs of one file.
    for (RunRecord& r : ReadCompleteRuns(root, report)) runs.push_back(std::move(r));
  }
  report.key_names = GroupKeyNames(runs);
  for (const RunGroup& group : GroupRuns(runs, report.key_names)) {
    report.groups.push_back(StatsOf(group));
  }
  report.comparisons = PaperComparisons(report.groups);
  return report;
}

std::string ReportMarkdown(const Report& r) {
  std::string out = fmt::format(
      "# Report: {}\n\nSweep '{}' ({}): {} runs complete, {} failed, {} planned. Each cell: mean ± "
      "half-width of the 95 % confidence interval over seeds (Student t); n is the number of "
      "seeds. Settling time is averaged over the runs in which some leg settled, navigation "
      "error over the runs in which some leg did not diverge (diverged_rate counts the others; "
      "docs/metrics.md).\n\n",
      r.file, r.sweep_name, r.sweep_id, r.runs_complete, r.runs_failed, r.runs_planned);
  std::vector<std::string> metrics;
  if (!r.groups.empty()) {
    for (const auto& [name, m] : r.groups.front().metrics) metrics.push_back(name);
  }
  std::string head = "|", rule = "|";
  for (const std::string& k : r.key_names) {
    head += " " + k + " |";
    rule += "---|";
  }
  head += " n |";
  rule += "---|";
  for (const std::string& m : metrics) {
    head += " " + m + " |";
    rule += "---|";
  }
  out += "## Metrics per group\n\n" + head + "\n" + rule + "\n";
  for (const GroupStats& g : r.groups) {
    std::string row = "|";
    for (const std::string& k : r.key_names) row += " " + g.keys.at(k) + " |";
    int n = 0;
    for (const auto& [name, m] : g.metrics) n = std::max(n, m.n);
    row += fmt::format(" {} |", n);
    for (const auto& [name, m] : g.metrics) row += " " + Cell(m, PrecisionOf(name)) + " |";
    out += row + "\n";
  }
  out += "\n## The paper's comparisons (AirPilot against each comparator, change of the mean)\n\n";
  if (r.comparisons.empty()) {
    out +=
        "No comparison: the file has no airpilot group with a px4-default, steady-state or "
        "tuned-pid group of the same other keys.\n";
    return out;
  }
  out +=
      "| metric | versus | group | airpilot | versus mean | change | paper |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const Comparison& c : r.comparisons) {
    out += fmt::format("| {} | {} | {} | {:.3f} (n={}) | {:.3f} (n={}) | {:+.1f} % | {:+.0f} % |\n",
                       c.metric, c.versus, Context(c.context), c.ours, c.n_ours, c.theirs,
                       c.n_theirs, c.change_pct, c.paper_pct);
  }
  return out;
}

std::string CsvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string ReportCsv(const Report& r) {
  // RFC 4180 with LF line ends: a field holding a comma, a quote, CR or LF (a vector axis value
  // "[ 5, 5, 1.5 ]", any string) is quoted, its quotes doubled.
  std::string out;
  for (const std::string& k : r.key_names) out += CsvField(k) + ",";
  out += "metric,mean,ci95,n\n";
  for (const GroupStats& g : r.groups) {
    for (const auto& [name, m] : g.metrics) {
      for (const std::string& k : r.key_names) out += CsvField(g.keys.at(k)) + ",";
      out += fmt::format("{},{},{},{}\n", CsvField(name), m.mean, m.ci95, m.n);
    }
  }
  return out;
}

std::string ReportJson(const Report& r) {
  JsonWriter j;
  j.BeginObject()
      .Value("file", r.file)
      .Value("sweep", r.sweep_name)
      .Value("sweep_id", r.sweep_id)
      .Value("runs_complete", r.runs_complete)
      .Value("runs_failed", r.runs_failed)
      .Value("runs_planned", static_cast<long>(r.runs_planned))
      .BeginArray("groups");
  for (const GroupStats& g : r.groups) {
    j.BeginObject().BeginObject("keys");
    for (const auto& [k, v] : g.keys) j.Value(k.c_str(), v);
    j.EndObject().BeginObject("metrics");
    for (const auto& [name, m] : g.metrics) {
      j.BeginObject(name.c_str())
          .Value("mean", m.mean)
          .Value("ci95", m.ci95)
          .Value("n", m.n)
          .EndObject();
    }
    j.EndObject().EndObject();
  }
  j.EndArray().BeginArray("comparisons");
  for (const Comparison& c : r.comparisons) {
    j.BeginObject().Value("metric", c.metric).Value("versus", c.versus).BeginObject("keys");
    for (const auto& [k, v] : c.context) j.Value(k.c_str(), v);
    j.EndObject()
        .Value("airpilot", c.ours)
        .Value("versus_mean", c.theirs)
        .Value("change_pct", c.change_pct)
        .Value("paper_pct", c.paper_pct)
        .Value("n_airpilot", c.n_ours)
        .Value("n_versus", c.n_theirs)
        .EndObject();
  }
  j.EndArray().EndObject();
  return j.str();
}

}  // namespace airpilot
