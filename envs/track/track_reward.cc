#include "envs/track/track_reward.h"

#include <cmath>

namespace airpilot {

double ComputeTrackReward(const RewardParams& reward, const TrackParams& track,
                          TrackRewardVariant variant, const TrackStepSummary& s) {
  double r = 0.0;
  if (s.max_tilt_deg > reward.tilt_limit) r -= reward.tilt_penalty;
  if (s.crashed) r -= reward.crash_penalty;
  switch (variant) {
    case TrackRewardVariant::kTracking:
      r -= track.error_weight * s.error_m * s.dt;
      break;
    case TrackRewardVariant::kPaper:
      if (s.lap_done) r += reward.settle_scale * std::exp(s.lap_speed_mps);
      break;
  }
  return r;
}

}  // namespace airpilot
