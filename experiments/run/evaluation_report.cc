#include "experiments/run/evaluation_report.h"

#include <chrono>

namespace airpilot {

EvaluationReport RunEvaluationReport(const std::string& controller,
                                     const ControllerFactory& factory, const EnvConfig& env,
                                     std::shared_ptr<const QuadrotorModel> model, int episodes,
                                     uint64_t seed, double wind_mps,
                                     const std::optional<Eigen::Vector3d>& target) {
  EvaluationReport report;
  report.controller = controller;
  report.episodes = episodes;
  report.seed = seed;
  report.wind_mps = wind_mps;
  const auto start = std::chrono::steady_clock::now();
  report.result = Evaluate(std::move(model), env, factory, episodes, seed, target,
                           RecordGainSchedule(env, report.schedule));
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace airpilot
