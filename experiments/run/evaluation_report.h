// Evaluation report: a config + a controller factory + episodes and seed (or one target) -> the
// evaluation's legs and summary, the first leg's gain schedule (the paper's Fig. 17) and the
// wall time. What `airpilot eval` and the Python `airpilot.evaluate` both print or return.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "experiments/config/env_setup.h"
#include "experiments/run/baselines.h"
#include "experiments/run/evaluation.h"
#include "experiments/run/policy_baselines.h"

namespace airpilot {

struct EvaluationReport {
  std::string controller;
  int episodes = 0;
  uint64_t seed = 0;
  double wind_mps = 0.0;  // the mean wind asked for (eval --wind), 0 for none
  double wall_s = 0.0;
  EvaluationResult result;
  std::vector<GainSample> schedule;  // empty unless the controller flies gains
};

EvaluationReport RunEvaluationReport(const std::string& controller,
                                     const ControllerFactory& factory, const EnvConfig& env,
                                     std::shared_ptr<const QuadrotorModel> model, int episodes,
                                     uint64_t seed, double wind_mps,
                                     const std::optional<Eigen::Vector3d>& target);

}  // namespace airpilot
