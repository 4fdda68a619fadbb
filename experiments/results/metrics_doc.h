// Metrics doc: the field tables of record_fields.h -> the markdown tables of docs/metrics.md
// (`airpilot metrics`, scripts/update_docs.sh; a test checks the doc carries them).
#pragma once

#include <string>

namespace airpilot {

// The leg metrics' table, then the evaluation means' table.
std::string MetricsMarkdown();

}  // namespace airpilot
