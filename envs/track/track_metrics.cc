#include "envs/track/track_metrics.h"

#include <algorithm>
#include <cmath>

namespace airpilot {

void TrackTracker::Configure(double period_s, double on_track_tolerance_m) {
  period_ = period_s;
  tolerance_ = on_track_tolerance_m;
}

void TrackTracker::Begin() {
  const double period = period_, tolerance = tolerance_;
  *this = TrackTracker{};
  period_ = period;
  tolerance_ = tolerance;
}

TrackStepEvent TrackTracker::Update(double t, double error_m, double progress_m,
                                    double max_tilt_deg, double energy_j) {
  ++steps_;
  time_ = t;
  last_error_ = error_m;
  sum_sq_ += error_m * error_m;
  max_error_ = std::max(max_error_, error_m);
  // A step that ends past the first lap's end (with a hair of slack for the sum of steps).
  if (t > period_ * (1.0 + 1e-9)) {
    ++steps_after_;
    sum_sq_after_ += error_m * error_m;
  }
  if (error_m <= tolerance_) {
    ++on_track_steps_;
    lap_on_track_m_ += progress_m;
  }
  energy_j_ += energy_j;
  max_tilt_deg_ = std::max(max_tilt_deg_, max_tilt_deg);
  TrackStepEvent event;
  const int laps = static_cast<int>(std::floor(t / period_ + 1e-9));
  if (laps > laps_) {
    laps_ = laps;
    event.lap_done = true;
    event.lap_speed_mps = lap_on_track_m_ / period_;
    lap_on_track_m_ = 0.0;
  }
  return event;
}

void TrackTracker::Diverge(double t) {
  ++steps_;
  time_ = t;
  diverged_ = true;
}

TrackMetrics TrackTracker::MetricsSoFar(bool crashed) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  TrackMetrics m;
  const int measured = steps_;
  if (diverged_) {
    m.rms_error_m = m.max_error_m = kNaN;
  } else if (measured > 0) {
    m.rms_error_m = std::sqrt(sum_sq_ / measured);
    m.max_error_m = max_error_;
    if (steps_after_ > 0) m.rms_error_after_first_lap_m = std::sqrt(sum_sq_after_ / steps_after_);
  }
  m.on_track_share = steps_ > 0 ? static_cast<double>(on_track_steps_) / steps_ : 0.0;
  m.energy_j = energy_j_;
  m.max_tilt_deg = max_tilt_deg_;
  m.duration_s = time_;
  m.laps = laps_;
  m.crashed = crashed;
  m.diverged = diverged_;
  m.invalid_actions = invalid_actions_;
  return m;
}

TrackSummary SummariseTrack(const std::vector<TrackMetrics>& episodes,
                            const std::vector<double>& returns) {
  TrackSummary s;
  s.episodes = static_cast<int>(episodes.size());
  if (episodes.empty()) return s;
  int finite = 0, after = 0;
  for (const TrackMetrics& e : episodes) {
    if (!e.diverged) {
      ++finite;
      s.rms_error_m += e.rms_error_m;
      s.max_error_m += e.max_error_m;
      if (std::isfinite(e.rms_error_after_first_lap_m)) {
        ++after;
        s.rms_error_after_first_lap_m += e.rms_error_after_first_lap_m;
      }
    }
    s.on_track_share += e.on_track_share;
    s.energy_j += e.energy_j;
    s.max_tilt_deg += e.max_tilt_deg;
    s.crash_share += e.crashed ? 1.0 : 0.0;
    s.diverged_share += e.diverged ? 1.0 : 0.0;
    s.invalid_action_share += e.invalid_actions > 0 ? 1.0 : 0.0;
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double n = s.episodes;
  s.rms_error_m = finite > 0 ? s.rms_error_m / finite : kNaN;
  s.max_error_m = finite > 0 ? s.max_error_m / finite : kNaN;
  s.rms_error_after_first_lap_m = after > 0 ? s.rms_error_after_first_lap_m / after : kNaN;
  s.on_track_share /= n;
  s.energy_j /= n;
  s.max_tilt_deg /= n;
  s.crash_share /= n;
  s.diverged_share /= n;
  s.invalid_action_share /= n;
  double total = 0.0;
  for (double r : returns) total += r;
  s.mean_return = returns.empty() ? 0.0 : total / static_cast<double>(returns.size());
  return s;
}

}  // namespace airpilot
