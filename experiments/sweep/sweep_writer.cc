#include "experiments/sweep/sweep_writer.h"

#include <fmt/format.h>

#include "experiments/config/toml_writer.h"

namespace airpilot {
namespace {

// The stored [sweep] table, through the config's TOML writer: it parses, and re-expands to the
// same runs.
std::string AxisLine(const SweepAxis& a) {
  std::string values;
  for (const std::string& v : a.toml) values += (values.empty() ? "" : ", ") + v;
  return config::QuoteTomlString(a.key) + " = [" + values + "]\n";
}

}  // namespace

std::string SweepTable(const SweepPlan& plan) {
  std::string t = "\n[sweep]\n";
  t += "name = " + config::QuoteTomlString(plan.name) + "\n";
  std::string seeds;
  for (int s : plan.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  t += "seeds = [" + seeds + "]\n";
  t += fmt::format("max_runs = {}\n\n[sweep.axes]\n", plan.max_runs);
  for (const SweepAxis& a : plan.axes) t += AxisLine(a);
  for (const SweepGroup& g : plan.groups) {
    t += "\n[sweep.groups." + config::FormatTomlKey(g.name) + "]\n";
    for (const SweepAxis& a : g.axes) t += AxisLine(a);
  }
  return t;
}

}  // namespace airpilot
