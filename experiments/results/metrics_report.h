// Metrics report: legs' LegMetrics -> JSON fields under the names of docs/metrics.md, or a
// plain-text table for a terminal.
#pragma once

#include <string>
#include <vector>

#include "envs/leg_metrics.h"
#include "experiments/results/json_writer.h"

namespace airpilot {

// Adds the metric fields of one leg to the object being written.
void WriteLegFields(JsonWriter& json, const LegMetrics& leg);
std::string LegTable(const std::vector<LegMetrics>& legs);

}  // namespace airpilot
