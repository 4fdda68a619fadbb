// Params of the PID baselines as the config sees them: the fixed gains of `fixed-pid` and the
// search that makes `tuned-pid`, under [baselines]; the paper's PID under [baselines.paper_pid].
#pragma once

#include <vector>

#include "common/params.h"

namespace airpilot {

// `paper-pid`: Eq. 5 at fixed gains with no Eq. 7 and no anti-windup, the PID of the paper's
// Fig. 11/12 (docs/baselines.md says why these defaults).
struct PaperPidParams {
  double kp = 1.0;              // 1/s: PX4's own MPC_XY_P is 0.95
  double ki = 0.2;              // 1/s^2: the top of the paper's Ki range
  double kd = 0.0;              // a P-I law on the error, as a position loop without damping
  double integral_limit = 0.0;  // m s, 0 = unlimited (windup, as the paper's figures show)

  void Describe(ParamList& p) {
    p.Add("kp", kp, "1/s", 0, 100, "paper-pid Kp (Eq. 5)");
    p.Add("ki", ki, "1/s^2", 0, 100, "paper-pid Ki (Eq. 5)");
    p.Add("kd", kd, "", 0, 100, "paper-pid Kd (Eq. 5)");
    p.Add("integral_limit", integral_limit, "m s", 0, 1e4,
          "paper-pid limit on the error integral's magnitude; 0 = unlimited");
  }
};

struct BaselineParams {
  double kp = 1.0;  // fixed-pid gains (1/s, 1/s^2, -): Kp at 1 m from the target asks 1 m/s
  double ki = 0.0;
  double kd = 0.2;
  int tune_budget = 64;  // tuned-pid: score evaluations of the cross-entropy search
  int tune_population = 16;
  int tune_elites = 4;
  int tune_targets = 4;      // training targets each candidate is flown to
  int tune_seed = 0;         // training targets and search draws
  PaperPidParams paper_pid;  // its own section, [baselines.paper_pid]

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
    if (tune_elites > tune_population)
      return {{"tune_elites", "must be <= tune_population", {"tune_population"}}};
    return {};
  }
};

}  // namespace airpilot
