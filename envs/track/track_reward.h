// Track reward: one agent step of the tracking task (error to the reference, a finished lap,
// tilt, crash) -> a scalar, by a named variant (TrackRewardVariant, parsed once). Pure.
#pragma once

#include "envs/reward.h"
#include "envs/track/track_params.h"

namespace airpilot {

struct TrackStepSummary {
  double error_m = 0.0;        // to the reference at the step's end
  double dt = 0.04;            // s, the agent step
  bool lap_done = false;       // the reference finished a lap at the step's end
  double lap_speed_mps = 0.0;  // valid when lap_done (TrackTracker::Update)
  double max_tilt_deg = 0.0;   // over the step
  bool crashed = false;
};

// Both variants keep the paper's large-angle penalty and [reward]'s crash penalty:
// kTracking: -track.error_weight x error x dt on every step (dense);
// kPaper: Eq. 10, reward.settle_scale x exp(lap speed), once per finished lap (sparse): Eq. 8-10
// read for tracking, the on-track distance of the lap as Distance and the lap's time as time.
double ComputeTrackReward(const RewardParams& reward, const TrackParams& track,
                          TrackRewardVariant variant, const TrackStepSummary& s);

}  // namespace airpilot
