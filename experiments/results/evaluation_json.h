// Evaluation JSON: an EvaluationReport -> the one JSON object of `airpilot eval --json` (the
// summary fields of the metric table, the gain schedule, every leg), which the Python
// `airpilot.evaluate` returns as a dict.
#pragma once

#include <string>

#include "experiments/run/evaluation_report.h"

namespace airpilot {

std::string EvaluationJson(const EvaluationReport& report);

}  // namespace airpilot
