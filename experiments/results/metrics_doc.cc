#include "experiments/results/metrics_doc.h"

#include "experiments/results/record_fields.h"

namespace airpilot {
namespace {

std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

template <class T>
std::string Unit(const Field<T>& f) {
  return f.kind == FieldKind::kFlag ? "bool" : f.units;
}

}  // namespace

std::string MetricsMarkdown() {
  std::string out =
      "| JSON name | HDF5 column | unit | definition |\n"
      "|---|---|---|---|\n";
  const auto& legs = LegFields();
  for (size_t i = 0; i < legs.size();) {
    size_t end = i + 1;
    while (end < legs.size() && legs[end].json == legs[i].json) ++end;
    std::string json = "`" + legs[i].json + "`", columns;
    for (size_t k = i; k < end; ++k) columns += (k == i ? "`" : ", `") + legs[k].name + "`";
    if (end - i > 1) json += " (x, y, z)";
    out +=
        "| " + json + " | " + columns + " | " + Unit(legs[i]) + " | " + Cell(legs[i].doc) + " |\n";
    i = end;
  }
  out +=
      "\nThe evaluation means, under the same names in `airpilot eval --json`, `airpilot train "
      "--json` (all but `legs`) and the HDF5 `evaluation/summary` attributes (see Evaluation "
      "below):\n\n"
      "| name | unit | definition |\n"
      "|---|---|---|\n";
  for (const auto& f : SummaryFields()) {
    out += "| `" + f.name + "` | " + Unit(f) + " | " + Cell(f.doc) + " |\n";
  }
  return out;
}

}  // namespace airpilot
