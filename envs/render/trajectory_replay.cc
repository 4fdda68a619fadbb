#include "envs/render/trajectory_replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/errors.h"

namespace airpilot::render {
namespace {

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::vector<Eigen::Vector3d> Thin(const std::vector<Eigen::Vector3d>& points, size_t most) {
  if (points.size() <= most) return points;
  std::vector<Eigen::Vector3d> kept;
  const double stride = static_cast<double>(points.size() - 1) / static_cast<double>(most - 1);
  for (size_t i = 0; i < most; ++i) {
    kept.push_back(
        points[std::min(points.size() - 1, static_cast<size_t>(std::lround(i * stride)))]);
  }
  return kept;
}

// Distance from p to the segment a-b.
double SegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

std::vector<int> SimplifyPath(const std::vector<TrajectorySample>& samples, double tolerance) {
  const int n = static_cast<int>(samples.size());
  if (n <= 2) {
    std::vector<int> all(n);
    for (int i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  // Ramer-Douglas-Peucker with an explicit stack (a long flight would recurse too deep).
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<int, int>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    const auto [first, last] = stack.back();
    stack.pop_back();
    double worst = 0.0;
    int at = -1;
    for (int i = first + 1; i < last; ++i) {
      const double d =
          SegmentDistance(samples[i].position, samples[first].position, samples[last].position);
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (at >= 0 && worst > tolerance) {
      keep[at] = 1;
      stack.push_back({first, at});
      stack.push_back({at, last});
    }
  }
  std::vector<int> kept;
  for (int i = 0; i < n; ++i) {
    if (keep[i]) kept.push_back(i);
  }
  return kept;
}

void CheckTrajectory(const Trajectory& run, const std::string& label) {
  const std::string who = label + " (controller '" + run.controller + "')";
  if (run.samples.empty()) throw BadInputError(who + ": the trajectory has no samples");
  for (size_t i = 0; i < run.samples.size(); ++i) {
    const TrajectorySample& s = run.samples[i];
    const std::string at = who + ": sample " + std::to_string(i) + " ";
    if (!std::isfinite(s.time_s)) throw BadInputError(at + "has a non-finite time");
    if (i > 0 && s.time_s < run.samples[i - 1].time_s) {
      throw BadInputError(at + "goes back in time");
    }
    if (!Finite(s.position)) throw BadInputError(at + "has a non-finite position");
    if (!s.attitude.coeffs().allFinite() || s.attitude.norm() < 1e-9) {
      throw BadInputError(at + "has no valid attitude quaternion");
    }
    if (!Finite(s.velocity) || !Finite(s.target) || !Finite(s.gains)) {
      throw BadInputError(at + "has a non-finite velocity, target or gain");
    }
  }
  for (size_t i = 0; i < run.planned_path.size(); ++i) {
    if (!Finite(run.planned_path[i])) {
      throw BadInputError(who + ": planned path point " + std::to_string(i) + " is not finite");
    }
  }
}

ReplayState StateAt(const Trajectory& run, double time_s, bool interpolate) {
  const std::vector<TrajectorySample>& s = run.samples;
  // Frame times (first + k / fps) and sample times (steps * dt) are computed differently: a frame
  // within kTimeTolerance of a sample shows that sample exactly instead of the one before it.
  const double t = time_s + kTimeTolerance;
  // The first sample after t; the one before it is the held one.
  const auto after = std::upper_bound(
      s.begin(), s.end(), t, [](double t, const TrajectorySample& x) { return t < x.time_s; });
  const size_t next = static_cast<size_t>(after - s.begin());
  const size_t i = next == 0 ? 0 : next - 1;
  const TrajectorySample& a = s[i];
  ReplayState r;
  r.time_s = time_s;
  r.sample = static_cast<int>(i);
  r.position = a.position;
  r.attitude = a.attitude.normalized();
  r.velocity = a.velocity;
  r.target = a.target;
  r.gains = a.gains;
  if (interpolate && next > 0 && next < s.size() && t > a.time_s + 2 * kTimeTolerance) {
    const TrajectorySample& b = s[next];
    const double alpha = (time_s - a.time_s) / (b.time_s - a.time_s);
    r.position = a.position + alpha * (b.position - a.position);
    r.velocity = a.velocity + alpha * (b.velocity - a.velocity);
    r.attitude = a.attitude.normalized().slerp(alpha, b.attitude.normalized());
  }
  return r;
}

TrajectoryReplay::TrajectoryReplay(const Trajectory& run, bool interpolate)
    : run_(run), interpolate_(interpolate) {
  // Each trail segment is one draw call in MuJoCo's renderer, which costs more on llvmpipe than
  // its pixels: keep only the points that bend the path by more than the tolerance.
  for (double tolerance = kTrailTolerance;; tolerance *= 2) {
    trail_samples_ = SimplifyPath(run.samples, tolerance);
    if (static_cast<int>(trail_samples_.size()) <= kMaxTrailPoints) break;
  }
  trail_points_.clear();
  for (int i : trail_samples_) trail_points_.push_back(run.samples[i].position);
  planned_ = Thin(run.planned_path, kMaxPlannedPoints);
  Seek(first_time());
}

void TrajectoryReplay::Seek(double time_s) {
  state_ = StateAt(run_, time_s, interpolate_);
  trail_visible_ = static_cast<int>(
      std::upper_bound(trail_samples_.begin(), trail_samples_.end(), state_.sample) -
      trail_samples_.begin());
  const double error = (state_.position - state_.target).norm();
  // Controllers that fly position or velocity setpoints (PX4's default, pure DRL) record no gains.
  char gains[48] = "-";
  if (!state_.gains.isZero()) {
    std::snprintf(gains, sizeof(gains), "%.2f %.3f %.2f", state_.gains.x(), state_.gains.y(),
                  state_.gains.z());
  }
  std::snprintf(values_, sizeof(values_), "%.2f s\n%.3f m\n%.2f m/s\n%s\n%.60s", state_.time_s,
                error, state_.velocity.norm(), gains,
                run_.controller.empty() ? "(unnamed)" : run_.controller.c_str());
}

std::span<const Eigen::Vector3d> TrajectoryReplay::trail() const {
  return {trail_points_.data(), static_cast<size_t>(trail_visible_)};
}

double TrajectoryReplay::TravelAzimuth(double fallback) const {
  const Eigen::Vector3d d = run_.samples.back().position - run_.samples.front().position;
  if (d.head<2>().norm() < 0.1) return fallback;
  return std::atan2(d.y(), d.x()) * 180.0 / M_PI;
}

}  // namespace airpilot::render
