#include "experiments/config/run_checks.h"

#include <fmt/format.h>

#include "experiments/config/controllers.h"
#include "experiments/config/param_format.h"

namespace airpilot {
namespace {

std::string Point(const Vec3Param& p) {
  return fmt::format("({}, {}, {})", config::FormatNumber(p[0]), config::FormatNumber(p[1]),
                     config::FormatNumber(p[2]));
}

}  // namespace

std::vector<ParamError> ValidateEvaluationTarget(const EvaluationParams& evaluation,
                                                 const TaskParams& task) {
  if (evaluation.targets != "fixed" || task.InsideArena(evaluation.target)) return {};
  return {{"target",
           fmt::format("{} is outside the arena task.arena_min..task.arena_max = {}..{} (every "
                       "episode of evaluation.targets = \"fixed\" flies to it)",
                       Point(evaluation.target), Point(task.arena_min), Point(task.arena_max)),
           {"targets", "task.arena_min", "task.arena_max"}}};
}

std::vector<ParamError> ValidateBaselineGains(const BaselineParams& baselines,
                                              const TaskParams& task,
                                              const std::string& controller) {
  const ControllerInfo* info = LookupController(controller);
  if (!info || !info->flies_baseline_gains()) return {};
  struct Gain {
    const char* name;
    double value, lo, hi;
  };
  const Gain gains[] = {{"kp", baselines.kp, task.kp_min, task.kp_max},
                        {"ki", baselines.ki, task.ki_min, task.ki_max},
                        {"kd", baselines.kd, task.kd_min, task.kd_max}};
  std::vector<ParamError> errors;
  for (const Gain& g : gains) {
    if (g.value >= g.lo && g.value <= g.hi) continue;
    const std::string lo = fmt::format("task.{}_min", g.name),
                      hi = fmt::format("task.{}_max", g.name);
    errors.push_back({g.name,
                      fmt::format("{} is outside {}..{} = [{}, {}], the env's gain range that {} "
                                  "flies in",
                                  config::FormatNumber(g.value), lo, hi, config::FormatNumber(g.lo),
                                  config::FormatNumber(g.hi), controller),
                      {lo, hi}});  // run.controller only decides that the check applies
  }
  return errors;
}

}  // namespace airpilot
