// `airpilot report results.h5 [more.h5 ...]`: a results file (or several, pooled) -> the table of
// every metric per group with 95 % confidence intervals and the paper's comparisons; markdown, CSV
// (--format csv) or JSON.
#include <fmt/format.h>

#include "experiments/cli/cli_common.h"
#include "experiments/results/report.h"

namespace airpilot {
namespace {

struct ReportOptions {
  std::vector<std::string> files;
  std::string format = "markdown";
  bool json = false;
};

}  // namespace

void RegisterReportCommand(CLI::App& app, int* exit_code) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "statistics over seeds of a results file");
  cmd->add_option("files", o->files,
                  "results files (HDF5) of a sweep, shard, merge, mission or flight (airpilot "
                  "fly --out); several are reported together, their runs side by side")
      ->required();
  cmd->add_option("--format", o->format, "markdown or csv")
      ->check(CLI::IsMember({"markdown", "csv"}));
  cmd->add_flag("--json", o->json, "print one JSON object on stdout");
  cmd->callback([o, exit_code] {
    *exit_code = RunGuarded("report", [&] {
      const Report r = BuildReport(o->files);
      if (o->json)
        fmt::print("{}\n", ReportJson(r));
      else if (o->format == "csv")
        fmt::print("{}", ReportCsv(r));
      else
        fmt::print("{}", ReportMarkdown(r));
      return kExitOk;
    });
  });
}

}  // namespace airpilot
