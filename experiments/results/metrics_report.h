// Metrics report: records -> their fields (record_fields.h) as JSON members under the names of
// docs/metrics.md, or as plain text for a terminal. Nothing here names a metric.
#pragma once

#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "envs/leg_metrics.h"
#include "experiments/results/json_writer.h"
#include "experiments/results/record_fields.h"

namespace airpilot {

// Adds every field of `record` to the object being written, in the table's order: counts as
// integers, flags as booleans, a vector's components as one array under its JSON key.
// `include`, if given, picks the fields.
template <class T>
void WriteFields(JsonWriter& j, const std::vector<Field<T>>& fields, const T& record,
                 const std::type_identity_t<std::function<bool(const Field<T>&)>>& include = {}) {
  for (size_t i = 0; i < fields.size();) {
    const Field<T>& f = fields[i];
    size_t end = i + 1;
    while (end < fields.size() && fields[end].json == f.json) ++end;
    if (include && !include(f)) {
      i = end;
      continue;
    }
    if (end - i > 1) {
      j.BeginArray(f.json.c_str());
      for (; i < end; ++i) j.Value(nullptr, fields[i].get(record));
      j.EndArray();
      continue;
    }
    const double v = f.get(record);
    if (f.kind == FieldKind::kFlag)
      j.Value(f.json.c_str(), v != 0.0);
    else if (f.kind == FieldKind::kCount)
      j.Value(f.json.c_str(), static_cast<long>(v));
    else
      j.Value(f.json.c_str(), v);
    i = end;
  }
}

// One row per leg, a column per leg field with a precision (record_fields.h).
std::string LegTable(const std::vector<LegMetrics>& legs);

// "name value unit, ..." over the summary fields with a precision, for one line of text.
std::string SummaryLine(const EvaluationSummary& summary);

}  // namespace airpilot
