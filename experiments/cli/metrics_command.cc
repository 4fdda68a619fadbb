// `airpilot metrics`: the metric tables of experiments/results/record_fields.h as the markdown of
// docs/metrics.md, so that the doc is generated from the code (scripts/update_docs.sh).
#include <fmt/format.h>

#include "experiments/cli/cli_common.h"
#include "experiments/results/metrics_doc.h"

namespace airpilot {

void RegisterMetricsCommand(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "metrics", "print the metrics' names, units and definitions as docs/metrics.md's tables");
  cmd->callback([exit_code] {
    *exit_code = RunGuarded("metrics", [] {
      fmt::print("{}", MetricsMarkdown());
      return kExitOk;
    });
  });
}

}  // namespace airpilot
