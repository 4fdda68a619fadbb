// TrackTracker: per agent step (time, position error to the reference, tilt, energy, the
// reference's progress) of one tracking episode -> laps, the on-track distance of Eq. 8 read
// for tracking, and the episode's TrackMetrics (docs/tracking.md) when it ends.
#pragma once

#include <limits>
#include <vector>

namespace airpilot {

struct TrackMetrics {
  // Over every agent step of the episode (the error at each step's end against the reference
  // at that time); NaN for an episode whose physics diverged (never 0: a perfect flight).
  double rms_error_m = 0.0;
  double max_error_m = 0.0;
  // RMS over the steps after the first lap (t > period): the start-up transient left out; NaN
  // when the episode ended within its first lap, or diverged.
  double rms_error_after_first_lap_m = std::numeric_limits<double>::quiet_NaN();
  double on_track_share = 0.0;  // share of steps within track.on_track_tolerance
  double energy_j = 0.0;        // rotor shaft work
  double max_tilt_deg = 0.0;
  double duration_s = 0.0;
  int laps = 0;  // laps of the reference completed during the episode
  bool crashed = false;
  bool diverged = false;
  int invalid_actions = 0;  // agent steps whose action had a non-finite component (replaced)

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.rms_error_m, s.max_error_m, s.rms_error_after_first_lap_m, s.on_track_share, s.energy_j,
          s.max_tilt_deg, s.duration_s, s.laps, s.crashed, s.diverged, s.invalid_actions);
  }
};

// What one step of the tracker tells the reward.
struct TrackStepEvent {
  bool lap_done = false;       // the reference completed a lap at this step's end
  double lap_speed_mps = 0.0;  // valid when lap_done: Eq. 9 read for tracking (see Update)
};

class TrackTracker {
 public:
  void Configure(double period_s, double on_track_tolerance_m);
  void Begin();
  // One agent step ended at time `t` (s, since the episode began) with the drone `error_m` from
  // the reference; the reference moved `progress_m` along its curve during the step. A lap ends
  // when t passes a whole number of periods; its speed is the reference distance flown while the
  // drone was on track (within the tolerance) over the lap's time: Eq. 8 and 9 with the on-track
  // distance as Distance and the period as the time.
  TrackStepEvent Update(double t, double error_m, double progress_m, double max_tilt_deg,
                        double energy_j);
  // A step whose physics diverged: it counts as time, but its position is no measurement, so
  // the episode's errors become NaN.
  void Diverge(double t);
  void CountInvalidAction() { ++invalid_actions_; }
  // The episode so far.
  TrackMetrics MetricsSoFar(bool crashed) const;

  int steps() const { return steps_; }
  double last_error() const { return last_error_; }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.period_, s.tolerance_, s.steps_, s.sum_sq_, s.max_error_, s.steps_after_,
          s.sum_sq_after_, s.on_track_steps_, s.energy_j_, s.max_tilt_deg_, s.time_, s.laps_,
          s.lap_on_track_m_, s.diverged_, s.invalid_actions_, s.last_error_);
  }

 private:
  double period_ = 1.0;
  double tolerance_ = 0.25;
  int steps_ = 0;
  double sum_sq_ = 0.0;
  double max_error_ = 0.0;
  int steps_after_ = 0;
  double sum_sq_after_ = 0.0;
  int on_track_steps_ = 0;
  double energy_j_ = 0.0;
  double max_tilt_deg_ = 0.0;
  double time_ = 0.0;
  int laps_ = 0;
  double lap_on_track_m_ = 0.0;
  bool diverged_ = false;
  int invalid_actions_ = 0;
  double last_error_ = 0.0;
};

// The mean of a set of episodes, as the evaluation reports them: the error means over the
// episodes that did not diverge (NaN if all did; the after-first-lap mean over those that have
// it), the others over all episodes.
struct TrackSummary {
  int episodes = 0;
  double rms_error_m = 0.0;
  double max_error_m = 0.0;
  double rms_error_after_first_lap_m = 0.0;
  double on_track_share = 0.0;
  double energy_j = 0.0;
  double max_tilt_deg = 0.0;
  double crash_share = 0.0;
  double diverged_share = 0.0;
  double invalid_action_share = 0.0;
  double mean_return = 0.0;
};
TrackSummary SummariseTrack(const std::vector<TrackMetrics>& episodes,
                            const std::vector<double>& returns);

}  // namespace airpilot
