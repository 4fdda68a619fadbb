// ReferencePath: time (s, from the start of the episode) -> the reference's position, velocity
// and acceleration (m, m/s, m/s^2, ENU), all analytic. A closed curve flown once per period:
// a circle, a figure-eight (Gerono's lemniscate) or a closed list of waypoints with a
// trapezoidal speed law on each segment. t = 0 is a point on the curve (where the drone starts).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace airpilot {

// "circle" | "figure8" | "waypoints", parsed once (TrackParams::ShapeKind).
enum class PathShape { kCircle, kFigureEight, kWaypoints };

struct ReferencePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m, ENU
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s, ENU
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2, ENU
};

class ReferencePath {
 public:
  // Circle of `radius` about `center` in the horizontal plane at center.z, counter-clockwise
  // seen from above, one lap per `period`; t = 0 at center + (radius, 0, 0).
  static ReferencePath Circle(const Eigen::Vector3d& center, double radius, double period);
  // Gerono's lemniscate at height center.z: x = cx + size sin(w t), y = cy + size/2 sin(2 w t),
  // w = 2 pi / period: a figure-eight size wide either side of the centre along x (and half of
  // that along y), one lap per period; t = 0 at the crossing point, the centre.
  static ReferencePath FigureEight(const Eigen::Vector3d& center, double size, double period);
  // The closed polyline through `points` (at least 2; the last segment returns to the first),
  // one lap per period. Each segment takes a share of the period proportional to its length and
  // is flown from rest to rest with a trapezoidal speed law: constant acceleration over its
  // first quarter, constant speed over the middle half, constant deceleration over its last
  // quarter (peak speed 4/3 of the segment's mean). t = 0 at points[0]. Zero-length segments
  // take no time. The caller checks the points (TrackParams::Validate); a polyline of zero
  // length stays at points[0].
  static ReferencePath Waypoints(const std::vector<Eigen::Vector3d>& points, double period);

  // The reference at time t >= 0 (periodic: t wraps by the period; t < 0 is taken as 0).
  ReferencePoint At(double t) const;

  PathShape shape() const { return shape_; }
  double period() const { return period_; }  // s, one lap
  // Arc length of one lap (m): exact for the circle and the waypoints, by 4096-point
  // quadrature of the speed for the figure-eight (relative error below 1e-9).
  double lap_length() const { return lap_length_; }
  // Every point the curve reaches lies in [min, max] (an axis-aligned box, m, ENU): the
  // arena check of the config.
  Eigen::Vector3d bounds_min() const { return bounds_min_; }
  Eigen::Vector3d bounds_max() const { return bounds_max_; }

 private:
  PathShape shape_ = PathShape::kCircle;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double size_ = 1.0;
  double period_ = 1.0;
  double omega_ = 2.0 * 3.14159265358979323846;
  double lap_length_ = 0.0;
  Eigen::Vector3d bounds_min_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bounds_max_ = Eigen::Vector3d::Zero();
  // Waypoints: the corners and the time at which each segment starts (segment_start_[i] for the
  // segment points_[i] -> points_[i + 1 mod n]; segment_start_[n] = period).
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> segment_start_;
};

// "x y z; x y z; ..." (m, ENU; numbers separated by spaces or commas, points by ';') -> the
// points. Returns false with a message in `error` when the text is no such list (a point
// without three finite numbers, fewer than 2 points).
bool ParseWaypoints(const std::string& text, std::vector<Eigen::Vector3d>& points,
                    std::string& error);

}  // namespace airpilot
