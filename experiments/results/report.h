// Report: a results file -> its complete runs grouped by every swept key but the seed
// (controller x reward x wind, ...) -> per group and metric the mean and 95 % CI over seeds,
// and the paper's comparisons as percentages next to the paper's own -> markdown, CSV or JSON.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.h"
#include "experiments/results/statistics.h"

namespace airpilot {

struct GroupStats {
  std::map<std::string, std::string> keys;                     // key name -> value
  std::vector<std::pair<std::string, stats::MeanCi>> metrics;  // in SummaryFields order
  const stats::MeanCi* Find(const std::string& metric) const;
};

struct Comparison {
  std::string metric;
  std::string versus;                          // the comparator's controller
  std::map<std::string, std::string> context;  // the group's keys but the controller
  double ours = 0.0, theirs = 0.0;             // group means
  double change_pct = 0.0;                     // 100 (ours - theirs) / theirs
  double paper_pct = 0.0;
  int n_ours = 0, n_theirs = 0;
};

struct Report {
  std::string file, sweep_name, sweep_id;
  int runs_complete = 0, runs_failed = 0;
  int64_t runs_planned = 0;
  std::vector<std::string> key_names;  // run.controller first
  std::vector<GroupStats> groups;
  std::vector<Comparison> comparisons;
};

// A CSV field (RFC 4180): as it is, or in double quotes with its quotes doubled when it holds a
// comma, a quote, CR or LF.
std::string CsvField(std::string_view text);

// Throws BadInputError for a missing file or one that is not a results file.
Report BuildReport(const std::string& path);
// Several files as one report: their complete runs pooled and grouped together (file names,
// sweep names and ids joined with " + ").
Report BuildReport(const std::vector<std::string>& paths);

std::string ReportMarkdown(const Report& report);
// RFC 4180 CSV, one row per group and metric, LF line ends; fields quoted by CsvField.
std::string ReportCsv(const Report& report);
std::string ReportJson(const Report& report);

}  // namespace airpilot
