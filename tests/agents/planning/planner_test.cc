// The planner end to end: paths that keep the drone's radius, shortcuts that add no collision,
// waypoints at a spacing, determinism, and each kind of bad input refused with its reason.
#include "agents/planning/planner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot::planning {
namespace {

const Room kRoom{{0, 0, 0}, {10, 10, 3}};
const Eigen::Vector3d kStart(0.5, 0.5, 1.0), kGoal(9.5, 9.5, 1.5);

std::vector<Shape> Obstacles() {
  return {MakeCylinder("obstacle_pillar_a", {3, 3, 1.5}, 0.3, 1.5),
          MakeCylinder("obstacle_pillar_b", {6, 6.5, 1.5}, 0.25, 1.5),
          MakeBox("obstacle_crate", {5, 3, 0.75}, {0.8, 0.5, 0.75},
                  Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix()),
          MakeSphere("obstacle_ball", {7.5, 8, 1.5}, 0.4),
          MakeCapsule("obstacle_beam", {4.5, 6, 1.2}, 0.15, 2.0,
                      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix())};
}

// A wall across the room at y = 5 with a window in it (or none).
std::vector<Shape> Wall(bool window) {
  if (!window) return {MakeBox("obstacle_wall", {5, 5, 1.5}, {5, 0.1, 1.5})};
  return {MakeBox("obstacle_wall_left", {2.25, 5, 1.5}, {2.25, 0.1, 1.5}),
          MakeBox("obstacle_wall_right", {7.75, 5, 1.5}, {2.25, 0.1, 1.5}),
          MakeBox("obstacle_wall_below", {5, 5, 0.5}, {0.5, 0.1, 0.5}),
          MakeBox("obstacle_wall_above", {5, 5, 2.5}, {0.5, 0.1, 0.5})};
}

// The least clearance from the drone's centre to any obstacle or face along the polyline.
double Clearance(const Planner& planner, const Polyline& path) {
  double least = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < path.size(); ++i) {
    const int samples = 1 + static_cast<int>((path[i] - path[i - 1]).norm() / 0.005);
    for (int s = 0; s <= samples; ++s) {
      const Eigen::Vector3d p = path[i - 1] + (path[i] - path[i - 1]) * (double(s) / samples);
      for (const Shape& shape : planner.shapes()) least = std::min(least, SignedDistance(shape, p));
      for (int a = 0; a < 3; ++a)
        least = std::min({least, p[a] - kRoom.min[a], kRoom.max[a] - p[a]});
    }
  }
  return least;
}

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const PlanningError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlannerTest, PathsKeepTheDroneRadiusAndShortcutsAddNoCollision) {
  for (const std::vector<Shape>& shapes : {Obstacles(), Wall(true)}) {
    PlannerParams params;
    Planner planner(kRoom, shapes, params);
    const PlanResult r = planner.Plan(kStart, kGoal);
    EXPECT_EQ(r.path.front(), kStart);
    EXPECT_EQ(r.path.back(), kGoal);
    // Every point of both paths is within half a cell diagonal of a free cell centre.
    const double bound = params.inflation() - std::sqrt(3.0) / 2 * params.resolution;
    EXPECT_GE(Clearance(planner, r.grid_path), bound);
    EXPECT_GE(Clearance(planner, r.path), bound);
    EXPECT_GE(Clearance(planner, r.path), params.drone_radius);
    for (size_t i = 1; i < r.path.size(); ++i) {
      EXPECT_TRUE(SegmentFree(planner.grid(), r.path[i - 1], r.path[i]));
    }
    EXPECT_LE(r.length_m, r.grid_length_m + 1e-9);
    EXPECT_LT(r.path.size(), r.grid_path.size());
    EXPECT_GE(r.length_m, (kGoal - kStart).norm());
  }
}

TEST(PlannerTest, ShortcutNeverCutsThroughTheWindowFrame) {
  Planner planner(kRoom, Wall(true), PlannerParams{});
  const PlanResult r = planner.Plan(kStart, kGoal);
  // The path crosses the wall's plane only inside the window, with room to spare.
  for (size_t i = 1; i < r.path.size(); ++i) {
    const Eigen::Vector3d a = r.path[i - 1], b = r.path[i];
    if ((a.y() - 5) * (b.y() - 5) > 0) continue;
    const Eigen::Vector3d x = a + (b - a) * ((5 - a.y()) / (b.y() - a.y()));
    EXPECT_NEAR(x.x(), 5.0, 0.5 - 0.26);
    EXPECT_NEAR(x.z(), 1.5, 0.5 - 0.26);
  }
}

TEST(PlannerTest, WaypointsAtTheSpacingOrAtOneHertzOfTheCruiseSpeed) {
  for (double spacing : {0.0, 0.3}) {
    PlannerParams params;
    params.waypoint_spacing = spacing;
    params.cruise_speed = 0.8;
    Planner planner(kRoom, Obstacles(), params);
    const PlanResult r = planner.Plan(kStart, kGoal);
    const double expected = spacing > 0 ? spacing : 0.8 / kSetpointRateHz;
    ASSERT_GE(r.waypoints.size(), static_cast<size_t>(r.length_m / expected));
    EXPECT_EQ(r.waypoints.front(), kStart);
    EXPECT_EQ(r.waypoints.back(), kGoal);
    double longest = 0;
    for (size_t i = 1; i < r.waypoints.size(); ++i) {
      longest = std::max(longest, (r.waypoints[i] - r.waypoints[i - 1]).norm());
      EXPECT_LT(DistanceToPolyline(r.path, r.waypoints[i]), 1e-9);  // on the path
    }
    EXPECT_LE(longest, expected + 1e-9);
    EXPECT_NEAR(PolylineLength(r.waypoints), r.length_m, 1e-9);  // the path itself
  }
}

TEST(PlannerTest, SameInputSamePath) {
  Planner a(kRoom, Obstacles(), PlannerParams{}), b(kRoom, Obstacles(), PlannerParams{});
  const PlanResult first = a.Plan(kStart, kGoal);
  EXPECT_EQ(first.path, a.Plan(kStart, kGoal).path);
  EXPECT_EQ(first.path, b.Plan(kStart, kGoal).path);
  EXPECT_EQ(first.expanded, b.Plan(kStart, kGoal).expanded);
}

TEST(PlannerTest, UniformCostsMinimiseSteps) {
  PlannerParams params;
  params.step_cost = "uniform";
  params.shortcut = false;
  Planner uniform(kRoom, Obstacles(), params);
  params.step_cost = "true";
  Planner true_cost(kRoom, Obstacles(), params);
  const PlanResult u = uniform.Plan(kStart, kGoal), t = true_cost.Plan(kStart, kGoal);
  // Uniform: no path has fewer steps; true costs: no path is shorter.
  EXPECT_LE(u.cost_cells, t.grid_path.size() - 3 + 1e-9);  // steps between the cell centres
  EXPECT_LE(t.grid_length_m, u.grid_length_m + 1e-9);
}

TEST(PlannerTest, EndpointsInObstaclesOrOutsideTheRoomAreRefusedByName) {
  Planner planner(kRoom, Obstacles(), PlannerParams{});
  EXPECT_NE(ErrorOf([&] {
              planner.Plan({3, 3, 1}, kGoal);
            }).find("start (3, 3, 1) is inside obstacle 'obstacle_pillar_a'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              planner.Plan(kStart, {3.5, 3, 1});
            }).find("goal (3.5, 3, 1) is inside the inflation of obstacle 'obstacle_pillar_a'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              planner.Plan({-1, 0.5, 1}, kGoal);
            }).find("outside the room"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              planner.Plan(kStart, {9.5, 9.5, 2.8});
            }).find("from the ceiling"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              planner.Plan({0.1, 5, 1}, kGoal);
            }).find("minimum x"),
            std::string::npos);
}

TEST(PlannerTest, NoPathIsRefused) {
  Planner planner(kRoom, Wall(false), PlannerParams{});
  EXPECT_NE(ErrorOf([&] { planner.Plan(kStart, kGoal); }).find("no collision-free path"),
            std::string::npos);
  // A 1 m window is no path for a drone inflated to more than 0.5 m.
  PlannerParams wide;
  wide.safety_margin = 0.3;
  Planner blocked(kRoom, Wall(true), wide);
  const std::string e = ErrorOf([&] { blocked.Plan({1, 1, 1.5}, {9, 9, 1.5}); });
  EXPECT_NE(e.find("no collision-free path"), std::string::npos) << e;
}

TEST(PlannerTest, GridTooLargeForMemoryIsRefusedBeforeAllocating) {
  PlannerParams params;
  params.resolution = 0.001;  // 10^4 x 10^4 x 3000 cells: terabytes if it tried
  params.safety_margin = 0.1;
  const std::string e = ErrorOf([&] { Planner(kRoom, Obstacles(), params); });
  EXPECT_NE(e.find("planner.max_memory_mb"), std::string::npos) << e;
  EXPECT_NE(e.find("10000 x 10000 x 3000"), std::string::npos) << e;
  // The 5 cm target grid is within the default limit, and under 100 MB.
  EXPECT_LT(PlanningMemoryBytes(kRoom, 0.05), 100e6);
  params.resolution = 0.05;
  params.max_memory_mb = PlanningMemoryBytes(kRoom, 0.05) / 1e6 - 1;
  EXPECT_NE(ErrorOf([&] { Planner(kRoom, Obstacles(), params); }).find("over the limit"),
            std::string::npos);
}

TEST(PlannerTest, BadParamsAreRefusedByKey) {
  PlannerParams params;
  params.resolution = 0.3;  // needs a margin of at least 0.26 m
  EXPECT_NE(ErrorOf([&] { Planner(kRoom, {}, params); }).find("planner.safety_margin"),
            std::string::npos);
  params = PlannerParams{};
  params.step_cost = "cheap";
  EXPECT_NE(ErrorOf([&] { Planner(kRoom, {}, params); }).find("planner.step_cost"),
            std::string::npos);
}

}  // namespace
}  // namespace airpilot::planning
