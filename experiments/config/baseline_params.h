// Params of the PID baselines as the config sees them: the fixed gains of `fixed-pid` and the
// search that makes `tuned-pid`, under [baselines].
#pragma once

#include <vector>

#include "common/params.h"

namespace airpilot {

struct BaselineParams {
  double kp = 1.0;  // fixed-pid gains (1/s, 1/s^2, -): Kp at 1 m from the target asks 1 m/s
  double ki = 0.0;
  double kd = 0.2;
  int tune_budget = 64;  // tuned-pid: score evaluations of the cross-entropy search
  int tune_population = 16;
  int tune_elites = 4;
  int tune_targets = 4;  // training targets each candidate is flown to
  int tune_seed = 0;     // training targets and search draws

  void Describe(ParamList& p) {
    p.Add("kp", kp, "1/s", 0, 100, "fixed-pid Kp (also the tuner's start)");
    p.Add("ki", ki, "1/s^2", 0, 100, "fixed-pid Ki (also the tuner's start)");
    p.Add("kd", kd, "", 0, 100, "fixed-pid Kd (also the tuner's start)");
    p.Add("tune_budget", tune_budget, "", 1, 1e6, "tuned-pid: candidates scored in all");
    p.Add("tune_population", tune_population, "", 2, 1e4, "tuned-pid: candidates per generation");
    p.Add("tune_elites", tune_elites, "", 1, 1e4, "tuned-pid: best candidates refitted to");
    p.Add("tune_targets", tune_targets, "", 1, 1e4, "tuned-pid: training targets per candidate");
    p.Add("tune_seed", tune_seed, "", 0, 2147483647, "tuned-pid: seed of targets and search");
  }
  std::vector<ParamError> Validate() const {
    if (tune_elites > tune_population) return {{"tune_elites", "must be <= tune_population"}};
    return {};
  }
};

}  // namespace airpilot
