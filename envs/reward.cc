#include "envs/reward.h"

#include <cmath>

namespace airpilot {

void RewardParams::Describe(ParamList& p) {
  p.AddChoice("variant", variant, {"paper", "dense", "energy", "precision"},
              "reward variant, see docs/rewards.md");
  p.Add("settle_scale", settle_scale, "", 0, 1e6, "Eq. 10 factor of exp(EffectiveSpeed)");
  p.Add("tilt_limit", tilt_limit, "deg", 0, 180, "tilt beyond which each step is penalised");
  p.Add("tilt_penalty", tilt_penalty, "", 0, 1e6, "penalty per agent step beyond tilt_limit");
  p.Add("crash_penalty", crash_penalty, "", 0, 1e6, "penalty once on a crash");
  p.Add("progress_weight", progress_weight, "1/m", 0, 1e6, "dense: reward per metre gained");
  p.Add("energy_weight", energy_weight, "1/J", 0, 1e6, "energy: penalty per joule");
  p.Add("distance_weight", distance_weight, "1/(m s)", 0, 1e6,
        "precision: penalty per metre of distance per second");
}

std::vector<ParamError> RewardParams::Validate() const { return {}; }

RewardVariant RewardParams::VariantKind() const {
  if (variant == "dense") return RewardVariant::kDense;
  if (variant == "energy") return RewardVariant::kEnergy;
  if (variant == "precision") return RewardVariant::kPrecision;
  return RewardVariant::kPaper;
}

double ComputeReward(const RewardParams& params, RewardVariant variant, const StepSummary& s) {
  // Every variant keeps the paper's settle reward and large-angle penalty, so that they differ
  // only in the shaping they add.
  double r = 0.0;
  if (s.settled) r += params.settle_scale * std::exp(s.effective_speed);
  if (s.max_tilt_deg > params.tilt_limit) r -= params.tilt_penalty;
  if (s.crashed) r -= params.crash_penalty;
  switch (variant) {
    case RewardVariant::kPaper:
      break;
    case RewardVariant::kDense:
      r += params.progress_weight * (s.distance_before - s.distance_after);
      break;
    case RewardVariant::kEnergy:
      r -= params.energy_weight * s.energy_j;
      break;
    case RewardVariant::kPrecision:
      r -= params.distance_weight * s.distance_after * s.dt;
      break;
  }
  return r;
}

}  // namespace airpilot
