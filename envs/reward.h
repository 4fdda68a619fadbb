// Reward: one agent step's summary (distance, settle event, tilt, energy, crash) -> a scalar, by
// a named variant. Pure functions of the summary, so every variant is testable on its own.
#pragma once

#include <string>
#include <vector>

#include "common/params.h"

namespace airpilot {

// "paper" | "dense" | "energy" | "precision", parsed once (RewardParams::VariantKind).
enum class RewardVariant { kPaper, kDense, kEnergy, kPrecision };

struct RewardParams {
  std::string variant = "paper";  // paper | dense | energy | precision
  double settle_scale = 10.0;     // Eq. 10: settle_scale * exp(EffectiveSpeed)
  double tilt_limit = 30.0;       // deg: tilts beyond it are penalised
  double tilt_penalty = 10.0;     // per agent step beyond the tilt limit
  double crash_penalty = 0.0;     // once, on a crash (the paper gives none)
  double progress_weight = 10.0;  // dense: per metre of distance gained
  double energy_weight = 0.01;    // energy: per joule of rotor shaft work
  double distance_weight = 1.0;   // precision: per metre of distance per second

  void Describe(ParamList& p);
  std::vector<ParamError> Validate() const;
  // An unknown string maps to kPaper; the schema reports it.
  RewardVariant VariantKind() const;
};

// What happened during one agent step, as the reward sees it.
struct StepSummary {
  double distance_before = 0.0;  // m, to the target at the start of the step
  double distance_after = 0.0;   // m, at its end
  bool settled = false;          // the leg settled on this step (paper: 50 steps in tolerance)
  double effective_speed = 0.0;  // m/s, Eq. 9, valid when settled
  double max_tilt_deg = 0.0;     // over the step
  double energy_j = 0.0;         // rotor shaft work over the step
  double dt = 0.04;              // s, the agent step
  bool crashed = false;
};

// The env's per-step form: the variant parsed once, at construction.
double ComputeReward(const RewardParams& params, RewardVariant variant, const StepSummary& s);
inline double ComputeReward(const RewardParams& params, const StepSummary& s) {
  return ComputeReward(params, params.VariantKind(), s);
}

}  // namespace airpilot
