// The reference trajectories: on the curve they claim, velocity and acceleration against
// central finite differences of the position, laps, bounds, and the waypoint text.
#include "envs/track/reference_path.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot {
namespace {

using Eigen::Vector3d;

// Central differences of position (and of velocity) against the analytic velocity (and
// acceleration) at many times, away from the waypoint law's breakpoints (`skip` says which).
void ExpectDerivativesMatch(const ReferencePath& p, bool (*skip)(const ReferencePath&, double)) {
  const double h = 1e-5;
  int checked = 0;
  for (int k = 0; k < 997; ++k) {
    const double t = p.period() * (k + 0.5) / 997.0;
    if (skip && skip(p, t)) continue;
    const ReferencePoint r = p.At(t);
    const Vector3d v_fd = (p.At(t + h).position - p.At(t - h).position) / (2 * h);
    const Vector3d a_fd = (p.At(t + h).velocity - p.At(t - h).velocity) / (2 * h);
    EXPECT_LT((r.velocity - v_fd).norm(), 1e-6) << "t = " << t;
    EXPECT_LT((r.acceleration - a_fd).norm(), 1e-5) << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 900);
}

TEST(ReferencePathTest, CircleStartsOnItsCurveAndStaysOnIt) {
  const Vector3d c(1, 2, 1.5);
  const ReferencePath p = ReferencePath::Circle(c, 2.0, 10.0);
  EXPECT_LT((p.At(0).position - Vector3d(3, 2, 1.5)).norm(), 1e-12);
  for (double t = 0; t < 10; t += 0.37) {
    const ReferencePoint r = p.At(t);
    EXPECT_NEAR((r.position - c).norm(), 2.0, 1e-12);
    EXPECT_NEAR(r.velocity.norm(), 2.0 * 2 * M_PI / 10.0, 1e-12);  // constant speed
    EXPECT_NEAR(r.position.z(), 1.5, 1e-12);
  }
  // Counter-clockwise from above: a quarter lap later it is at +y.
  EXPECT_LT((p.At(2.5).position - Vector3d(1, 4, 1.5)).norm(), 1e-12);
  EXPECT_NEAR(p.lap_length(), 4 * M_PI, 1e-12);
  ExpectDerivativesMatch(p, nullptr);
}

TEST(ReferencePathTest, FigureEightIsGeronosLemniscateThroughItsCentre) {
  const Vector3d c(0, 0, 2);
  const double a = 3.0;
  const ReferencePath p = ReferencePath::FigureEight(c, a, 20.0);
  EXPECT_LT((p.At(0).position - c).norm(), 1e-12);
  EXPECT_LT((p.At(10).position - c).norm(), 1e-9);  // the crossing, half a lap later
  for (double t = 0; t < 20; t += 0.41) {
    const Vector3d q = p.At(t).position - c;
    // Gerono: x^4 = a^2 (x^2 - y^2), for x = a sin th, y = a sin th cos th = a/2 sin 2 th.
    EXPECT_NEAR(std::pow(q.x(), 4), a * a * (q.x() * q.x() - q.y() * q.y()), 1e-9);
    EXPECT_LE(std::abs(q.x()), a + 1e-12);
    EXPECT_LE(std::abs(q.y()), a / 2 + 1e-12);
  }
  // The arc length against a fine polyline of the curve.
  double length = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    length += (p.At(20.0 * (i + 1) / n).position - p.At(20.0 * i / n).position).norm();
  }
  EXPECT_NEAR(p.lap_length(), length, 1e-6);
  EXPECT_LT((p.bounds_max() - Vector3d(3, 1.5, 2)).norm(), 1e-12);
  ExpectDerivativesMatch(p, nullptr);
}

TEST(ReferencePathTest, ThePathIsPeriodic) {
  const ReferencePath p = ReferencePath::FigureEight(Vector3d(0, 0, 1), 1.0, 4.0);
  for (double t = 0.1; t < 4; t += 0.7) {
    EXPECT_LT((p.At(t).position - p.At(t + 8.0).position).norm(), 1e-9);
    EXPECT_LT((p.At(t).velocity - p.At(t + 4.0).velocity).norm(), 1e-9);
  }
  EXPECT_LT((p.At(-1.0).position - p.At(0.0).position).norm(), 1e-12);  // before start: start
}

// The square's corners are at t = 0, 2.5, 5, 7.5 and each segment's ramps end 0.625 s in.
bool NearWaypointBreak(const ReferencePath& p, double t) {
  const double seg = p.period() / 4, ramp = seg / 4;
  const double s = std::fmod(t, seg);
  for (double b : {0.0, ramp, seg - ramp, seg}) {
    if (std::abs(s - b) < 1e-3) return true;
  }
  return false;
}

TEST(ReferencePathTest, WaypointsVisitEachCornerAtRestWithTrapezoidalSpeed) {
  const std::vector<Vector3d> square = {{0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {0, 2, 1}};
  const ReferencePath p = ReferencePath::Waypoints(square, 10.0);
  EXPECT_NEAR(p.lap_length(), 8.0, 1e-12);
  for (int i = 0; i < 4; ++i) {
    const ReferencePoint r = p.At(2.5 * i);
    EXPECT_LT((r.position - square[i]).norm(), 1e-12) << i;
    EXPECT_LT(r.velocity.norm(), 1e-12) << i;  // at rest at the corner
  }
  // Mid-segment: the cruise speed, 4/3 of the mean (2 m in 2.5 s), along the edge, halfway.
  const ReferencePoint mid = p.At(1.25);
  EXPECT_LT((mid.position - Vector3d(1, 0, 1)).norm(), 1e-12);
  EXPECT_LT((mid.velocity - Vector3d(0.8 * 4 / 3, 0, 0)).norm(), 1e-12);
  EXPECT_LT(mid.acceleration.norm(), 1e-12);
  // In the ramp the acceleration is v_max / (T / 4).
  EXPECT_NEAR(p.At(0.3).acceleration.x(), (0.8 * 4 / 3) / 0.625, 1e-12);
  ExpectDerivativesMatch(p, NearWaypointBreak);
  // The velocity is continuous at the ramps' ends too (the position's derivative everywhere).
  for (double b : {0.625, 1.875, 3.125}) {
    EXPECT_LT((p.At(b - 1e-9).velocity - p.At(b + 1e-9).velocity).norm(), 1e-6) << b;
  }
}

TEST(ReferencePathTest, SegmentsTakeTimeInProportionToTheirLength) {
  const std::vector<Vector3d> line = {{0, 0, 1}, {3, 0, 1}};  // there (3 m) and back (3 m)
  const ReferencePath p = ReferencePath::Waypoints(line, 6.0);
  EXPECT_LT((p.At(3.0).position - Vector3d(3, 0, 1)).norm(), 1e-12);
  const std::vector<Vector3d> uneven = {{0, 0, 1}, {1, 0, 1}, {1, 3, 1}};  // 1 + 3 + sqrt(10)
  const ReferencePath q = ReferencePath::Waypoints(uneven, 1.0 + 3.0 + std::sqrt(10.0));
  EXPECT_LT((q.At(1.0).position - uneven[1]).norm(), 1e-12);
  EXPECT_LT((q.At(4.0).position - uneven[2]).norm(), 1e-12);
  EXPECT_LT((q.bounds_max() - Vector3d(1, 3, 1)).norm(), 1e-12);
}

TEST(ReferencePathTest, WaypointTextParsesOrSaysWhichPointIsWrong) {
  std::vector<Vector3d> pts;
  std::string error;
  ASSERT_TRUE(ParseWaypoints("0 0 1; 2,0,1.5 ;3 3 2;", pts, error)) << error;
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[1], Vector3d(2, 0, 1.5));
  EXPECT_FALSE(ParseWaypoints("0 0 1; 2 0", pts, error));
  EXPECT_NE(error.find("waypoint 2"), std::string::npos) << error;
  EXPECT_FALSE(ParseWaypoints("0 0 1; 2 0 1 4", pts, error));
  EXPECT_NE(error.find("waypoint 2"), std::string::npos) << error;
  EXPECT_FALSE(ParseWaypoints("0 0 1;; 2 0 1", pts, error));
  EXPECT_NE(error.find("waypoint 2 is empty"), std::string::npos) << error;
  EXPECT_FALSE(ParseWaypoints("0 0 1", pts, error));
  EXPECT_NE(error.find("at least 2"), std::string::npos) << error;
  EXPECT_FALSE(ParseWaypoints("0 0 x; 1 1 1", pts, error));
}

}  // namespace
}  // namespace airpilot
