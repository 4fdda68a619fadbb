#include "envs/track/reference_path.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace airpilot {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
// Each waypoint segment accelerates over this share of its time and decelerates over as much.
constexpr double kRampShare = 0.25;

}  // namespace

ReferencePath ReferencePath::Circle(const Eigen::Vector3d& center, double radius, double period) {
  ReferencePath p;
  p.shape_ = PathShape::kCircle;
  p.center_ = center;
  p.size_ = radius;
  p.period_ = period;
  p.omega_ = kTwoPi / period;
  p.lap_length_ = kTwoPi * radius;
  p.bounds_min_ = center - Eigen::Vector3d(radius, radius, 0.0);
  p.bounds_max_ = center + Eigen::Vector3d(radius, radius, 0.0);
  return p;
}

ReferencePath ReferencePath::FigureEight(const Eigen::Vector3d& center, double size,
                                         double period) {
  ReferencePath p;
  p.shape_ = PathShape::kFigureEight;
  p.center_ = center;
  p.size_ = size;
  p.period_ = period;
  p.omega_ = kTwoPi / period;
  // L = size * integral over one turn of sqrt(cos^2 th + cos^2 2th): the trapezoidal rule on a
  // smooth periodic integrand converges geometrically.
  constexpr int kPoints = 4096;
  double sum = 0.0;
  for (int i = 0; i < kPoints; ++i) {
    const double th = kTwoPi * i / kPoints;
    sum += std::hypot(std::cos(th), std::cos(2.0 * th));
  }
  p.lap_length_ = size * sum * kTwoPi / kPoints;
  p.bounds_min_ = center - Eigen::Vector3d(size, 0.5 * size, 0.0);
  p.bounds_max_ = center + Eigen::Vector3d(size, 0.5 * size, 0.0);
  return p;
}

ReferencePath ReferencePath::Waypoints(const std::vector<Eigen::Vector3d>& points, double period) {
  ReferencePath p;
  p.shape_ = PathShape::kWaypoints;
  p.period_ = period;
  p.points_ = points;
  const int n = static_cast<int>(points.size());
  std::vector<double> lengths(n, 0.0);
  for (int i = 0; i < n; ++i) {
    lengths[i] = (points[(i + 1) % n] - points[i]).norm();
    p.lap_length_ += lengths[i];
  }
  p.segment_start_.assign(n + 1, 0.0);
  double along = 0.0;
  for (int i = 0; i < n; ++i) {
    p.segment_start_[i] = p.lap_length_ > 0.0 ? period * along / p.lap_length_ : 0.0;
    along += lengths[i];
  }
  p.segment_start_[n] = period;
  p.bounds_min_ = p.bounds_max_ = n > 0 ? points[0] : Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : points) {
    p.bounds_min_ = p.bounds_min_.cwiseMin(q);
    p.bounds_max_ = p.bounds_max_.cwiseMax(q);
  }
  return p;
}

ReferencePoint ReferencePath::At(double t) const {
  double tau = std::fmod(std::max(t, 0.0), period_);
  if (!(tau >= 0.0)) tau = 0.0;  // a non-finite t
  ReferencePoint r;
  switch (shape_) {
    case PathShape::kCircle: {
      const double th = omega_ * tau, c = std::cos(th), s = std::sin(th);
      const double a = size_, w = omega_;
      r.position = center_ + Eigen::Vector3d(a * c, a * s, 0.0);
      r.velocity = Eigen::Vector3d(-a * w * s, a * w * c, 0.0);
      r.acceleration = Eigen::Vector3d(-a * w * w * c, -a * w * w * s, 0.0);
      return r;
    }
    case PathShape::kFigureEight: {
      const double th = omega_ * tau, a = size_, w = omega_;
      r.position = center_ + Eigen::Vector3d(a * std::sin(th), 0.5 * a * std::sin(2.0 * th), 0.0);
      r.velocity = Eigen::Vector3d(a * w * std::cos(th), a * w * std::cos(2.0 * th), 0.0);
      r.acceleration =
          Eigen::Vector3d(-a * w * w * std::sin(th), -2.0 * a * w * w * std::sin(2.0 * th), 0.0);
      return r;
    }
    case PathShape::kWaypoints:
      break;
  }
  const int n = static_cast<int>(points_.size());
  if (n == 0) return r;
  if (lap_length_ <= 0.0) {
    r.position = points_[0];
    return r;
  }
  // The segment holding tau: the last one that starts at or before it.
  int i = static_cast<int>(std::upper_bound(segment_start_.begin(), segment_start_.end() - 1, tau) -
                           segment_start_.begin()) -
          1;
  i = std::clamp(i, 0, n - 1);
  const Eigen::Vector3d& from = points_[i];
  const Eigen::Vector3d delta = points_[(i + 1) % n] - from;
  const double length = delta.norm();
  const double duration = segment_start_[i + 1] - segment_start_[i];
  if (length <= 0.0 || duration <= 0.0) {
    r.position = from;
    return r;
  }
  const Eigen::Vector3d dir = delta / length;
  const double ramp = kRampShare * duration;
  const double v_max = length / (duration - ramp);
  const double accel = v_max / ramp;
  const double s = std::clamp(tau - segment_start_[i], 0.0, duration);
  double d, v, acc;
  if (s < ramp) {
    d = 0.5 * accel * s * s, v = accel * s, acc = accel;
  } else if (s < duration - ramp) {
    d = 0.5 * accel * ramp * ramp + v_max * (s - ramp), v = v_max, acc = 0.0;
  } else {
    const double u = duration - s;
    d = length - 0.5 * accel * u * u, v = accel * u, acc = -accel;
  }
  r.position = from + d * dir;
  r.velocity = v * dir;
  r.acceleration = acc * dir;
  return r;
}

bool ParseWaypoints(const std::string& text, std::vector<Eigen::Vector3d>& points,
                    std::string& error) {
  points.clear();
  std::stringstream items(text);
  std::string item;
  int index = 0;
  while (std::getline(items, item, ';')) {
    std::replace(item.begin(), item.end(), ',', ' ');
    if (item.find_first_not_of(" \t\n\r") == std::string::npos) {
      // An empty entry is allowed only as a trailing ';'.
      if (items.peek() == std::char_traits<char>::eof()) break;
      error = "waypoint " + std::to_string(index + 1) + " is empty";
      return false;
    }
    std::istringstream in(item);
    Eigen::Vector3d q;
    std::string rest;
    if (!(in >> q[0] >> q[1] >> q[2]) || (in >> rest) || !q.allFinite()) {
      error = "waypoint " + std::to_string(index + 1) + " ('" + item +
              "') is not three finite numbers x y z (m, ENU)";
      return false;
    }
    points.push_back(q);
    ++index;
  }
  if (points.size() < 2) {
    error = "needs at least 2 waypoints \"x y z; x y z; ...\" (m, ENU), got " +
            std::to_string(points.size());
    return false;
  }
  return true;
}

}  // namespace airpilot
