// Path tools: line of sight through the grid, shortcutting, waypoints and polyline distances.
#include "agents/planning/path_tools.h"

#include <gtest/gtest.h>

#include <random>

#include "agents/planning/grid_astar.h"
#include "common/errors.h"
#include "tests/agents/planning/planning_test_support.h"

namespace airpilot::planning {
namespace {

TEST(PathToolsTest, SegmentFreeSeesEveryCellItCrosses) {
  // One blocked cell at (2, 2, 0); segments of a 1 m grid.
  const OccupancyGrid grid({{0, 0, 0}, {5, 5, 1}}, {MakeBox("b", {2.5, 2.5, 0.5}, {0.4, 0.4, 0.4})},
                           1.0, 0.0);
  EXPECT_FALSE(SegmentFree(grid, {0.5, 2.5, 0.5}, {4.5, 2.5, 0.5}));
  EXPECT_TRUE(SegmentFree(grid, {0.5, 1.5, 0.5}, {4.5, 1.5, 0.5}));
  EXPECT_FALSE(SegmentFree(grid, {0.5, 0.5, 0.5}, {4.5, 4.5, 0.5}));  // the diagonal through it
  EXPECT_FALSE(SegmentFree(grid, {1.5, 2.9, 0.5}, {3.5, 2.1, 0.5}));  // a shallow crossing
  EXPECT_TRUE(SegmentFree(grid, {1.5, 3.5, 0.5}, {3.6, 3.1, 0.5}));
  EXPECT_FALSE(SegmentFree(grid, {0.5, 0.5, 0.5}, {5.5, 0.5, 0.5}));  // leaves the grid
  // A diagonal step past the blocked cell's corner touches it only at the corner.
  EXPECT_TRUE(SegmentFree(grid, {1.5, 2.5, 0.5}, {2.5, 1.5, 0.5}));
}

TEST(PathToolsTest, ShortcutsOfRandomGridPathsStayOnFreeCellsAndNeverGrow) {
  for (int seed = 1; seed <= 20; ++seed) {
    const OccupancyGrid grid({{0, 0, 0}, {12, 12, 6}}, testing::RandomCellBoxes(12, 6, 0.3, seed),
                             1.0, 0.0);
    GridAStar astar(grid);
    const SearchResult r = astar.Search({0, 0, 0}, {11, 11, 5}, StepCosts::True());
    if (!r.found) continue;
    Polyline path;
    for (const Eigen::Vector3i& c : r.cells) path.push_back(grid.CellCenter(c));
    const Polyline shortcut = Shortcut(grid, path);
    EXPECT_EQ(shortcut.front(), path.front());
    EXPECT_EQ(shortcut.back(), path.back());
    EXPECT_LE(PolylineLength(shortcut), PolylineLength(path) + 1e-9);
    for (size_t i = 1; i < shortcut.size(); ++i) {
      ASSERT_TRUE(SegmentFree(grid, shortcut[i - 1], shortcut[i]));
      // Dense samples of each segment fall only in free cells (never exactly on a cell corner,
      // which a diagonal step touches and whose cell by floor() may be a blocked one beside).
      for (int s = 0; s < 200; ++s) {
        const Eigen::Vector3d p =
            shortcut[i - 1] + (shortcut[i] - shortcut[i - 1]) * ((s + 0.5) / 200.0);
        ASSERT_FALSE(grid.Blocked(grid.CellOf(p))) << "seed " << seed << " at " << p.transpose();
      }
    }
  }
}

TEST(PathToolsTest, WaypointsKeepVerticesAndSplitSegments) {
  const Polyline path = {{0, 0, 0}, {1, 0, 0}, {1, 2.5, 0}};
  const Polyline w = Waypoints(path, 1.0);
  // 1 m: one piece; 2.5 m: three pieces of 0.8333 m.
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w[1], path[1]);
  EXPECT_NEAR((w[2] - w[1]).norm(), 2.5 / 3, 1e-12);
  EXPECT_EQ(w.back(), path.back());
  EXPECT_THROW(Waypoints(path, 0.0), airpilot::BadInputError);
}

TEST(PathToolsTest, DistanceToPolyline) {
  const Polyline path = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}};
  EXPECT_DOUBLE_EQ(DistanceToPolyline(path, {1, 1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToPolyline(path, {3, 1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToPolyline(path, {-1, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToPolyline({{1, 1, 1}}, {1, 1, 3}), 2.0);
  EXPECT_DOUBLE_EQ(PolylineLength(path), 4.0);
}

TEST(PathToolsTest, NextWaypointOnArrivalOrByTheClockNeverPastTheLast) {
  const Polyline w = {{0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}};
  const SetpointMode reach = SetpointMode::kReach, timed = SetpointMode::kTimed;
  // Reach: the next one only within the acceptance radius of the current one (faces included).
  EXPECT_EQ(NextWaypoint(reach, 0.15, w, 1, {0.8, 0, 1}, 99), 1u);
  EXPECT_EQ(NextWaypoint(reach, 0.15, w, 1, {1, 0.15, 1}, 0), 2u);
  EXPECT_EQ(NextWaypoint(reach, 0.15, w, 2, {1, 0, 1}, 0), 2u);  // near an earlier one: stays
  EXPECT_EQ(NextWaypoint(reach, 0.15, w, 3, {3, 0, 1}, 0), 3u);  // the last one is kept
  // Timed: waypoint k at k s (kSetpointRateHz = 1), whether or not the drone kept up.
  EXPECT_EQ(NextWaypoint(timed, 0.15, w, 1, {0, 0, 1}, 0.99), 1u);
  EXPECT_EQ(NextWaypoint(timed, 0.15, w, 1, {0, 0, 1}, 1.0), 2u);
  // A clock summed from physics steps can read just under 1 s at 1 s: still waypoint 2.
  EXPECT_EQ(NextWaypoint(timed, 0.15, w, 1, {0, 0, 1}, 1.0 - 1e-12), 2u);
  EXPECT_EQ(NextWaypoint(timed, 0.15, w, 1, {0, 0, 1}, 2.5), 3u);
  EXPECT_EQ(NextWaypoint(timed, 0.15, w, 1, {0, 0, 1}, 1e6), 3u);
}

}  // namespace
}  // namespace airpilot::planning
