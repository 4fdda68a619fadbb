#include "experiments/results/metrics_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace airpilot {
namespace {

template <class T>
std::string Cell(const Field<T>& f, const T& record) {
  const double v = f.get(record);
  if (f.kind == FieldKind::kFlag) return v != 0.0 ? "yes" : "no";
  // "nan" and "inf" alone: no value has no unit (a diverged leg's error, an unsettled time).
  if (!std::isfinite(v)) return fmt::format("{}", v);
  return fmt::format("{:.{}f}", v, f.precision) + f.units;
}

}  // namespace

std::string LegTable(const std::vector<LegMetrics>& legs) {
  const std::vector<Field<LegMetrics>>& fields = LegFields();
  // Columns: the leg's row number, then each shown field; a vector's components share a column.
  std::vector<std::string> heads = {"#"};
  std::vector<std::vector<std::string>> rows(legs.size());
  for (size_t r = 0; r < legs.size(); ++r) rows[r].push_back(std::to_string(r));
  for (size_t i = 0; i < fields.size();) {
    const Field<LegMetrics>& f = fields[i];
    size_t end = i + 1;
    while (end < fields.size() && fields[end].json == f.json) ++end;
    if (f.precision >= 0) {
      heads.push_back(end - i > 1 ? f.json + " (" + f.units + ")" : f.json);
      for (size_t r = 0; r < legs.size(); ++r) {
        std::string cell;
        for (size_t k = i; k < end; ++k) {
          cell += (k == i ? "" : ", ") +
                  fmt::format("{:.{}f}", fields[k].get(legs[r]), fields[k].precision);
        }
        rows[r].push_back(end - i > 1 ? "(" + cell + ")" : Cell(f, legs[r]));
      }
    }
    i = end;
  }
  std::vector<size_t> width(heads.size());
  for (size_t c = 0; c < heads.size(); ++c) {
    width[c] = heads[c].size();
    for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
  }
  const auto line = [&](const std::vector<std::string>& cells) {
    std::string out;
    for (size_t c = 0; c < cells.size(); ++c) {
      out += fmt::format("{}{:>{}}", c ? " " : "", cells[c], width[c]);
    }
    return out + "\n";
  };
  std::string out = line(heads);
  for (const auto& row : rows) out += line(row);
  return out;
}

std::string SummaryLine(const EvaluationSummary& summary) {
  std::string out;
  for (const Field<EvaluationSummary>& f : SummaryFields()) {
    if (f.precision < 0) continue;
    out += (out.empty() ? "" : ", ") + f.name + " " + Cell(f, summary);
  }
  return out;
}

}  // namespace airpilot
