// A* against a plain Dijkstra on random grids: the same optimal cost, a heuristic that never
// overestimates and is consistent, valid and reproducible paths.
#include "agents/planning/grid_astar.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "tests/agents/planning/planning_test_support.h"

namespace airpilot::planning {
namespace {

using testing::Dijkstra;
using testing::Linear;
using testing::RandomCellBoxes;

const Room kSmallRoom{{0, 0, 0}, {12, 12, 6}};

class RandomGridTest : public ::testing::TestWithParam<int> {};

TEST_P(RandomGridTest, AStarCostEqualsDijkstraForBothCostModels) {
  const int seed = GetParam();
  const OccupancyGrid grid(kSmallRoom, RandomCellBoxes(12, 6, 0.3, seed), 1.0, 0.0);
  GridAStar astar(grid);
  const Eigen::Vector3i start(0, 0, 0), goal(11, 11, 5);
  for (const StepCosts& costs : {StepCosts::True(), StepCosts::Uniform()}) {
    const std::vector<uint64_t> dist = Dijkstra(grid, start, costs);
    const SearchResult r = astar.Search(start, goal, costs);
    const uint64_t expected = dist[Linear(grid.dims(), goal)];
    if (expected == std::numeric_limits<uint64_t>::max()) {
      EXPECT_FALSE(r.found);
      continue;
    }
    ASSERT_TRUE(r.found) << "seed " << seed;
    EXPECT_EQ(r.cost, expected) << "seed " << seed;
    // The path is made of free neighbouring cells, and its step costs add up to the cost.
    ASSERT_EQ(r.cells.front(), start);
    ASSERT_EQ(r.cells.back(), goal);
    uint64_t sum = 0;
    for (size_t i = 1; i < r.cells.size(); ++i) {
      const Eigen::Vector3i step = r.cells[i] - r.cells[i - 1];
      ASSERT_LE(step.cwiseAbs().maxCoeff(), 1);
      ASSERT_FALSE(grid.Blocked(r.cells[i]));
      const int axes = (step.array() != 0).count();
      ASSERT_GE(axes, 1);
      sum += axes == 1 ? costs.axis1 : axes == 2 ? costs.axis2 : costs.axis3;
    }
    EXPECT_EQ(sum, r.cost);
  }
}

TEST_P(RandomGridTest, HeuristicNeverOverestimatesAndIsConsistent) {
  const int seed = GetParam();
  const OccupancyGrid grid(kSmallRoom, RandomCellBoxes(12, 6, 0.25, 100 + seed), 1.0, 0.0);
  const Eigen::Vector3i goal(11, 11, 5);
  for (const StepCosts& costs : {StepCosts::True(), StepCosts::Uniform()}) {
    // Costs are symmetric, so Dijkstra from the goal gives every cell's true cost to it.
    const std::vector<uint64_t> to_goal = Dijkstra(grid, goal, costs);
    const GridDims& d = grid.dims();
    for (int k = 0; k < d.nz; ++k) {
      for (int j = 0; j < d.ny; ++j) {
        for (int i = 0; i < d.nx; ++i) {
          const Eigen::Vector3i c(i, j, k);
          const Eigen::Vector3i e = c - goal;
          const uint64_t h = OctileHeuristic(costs, e.x(), e.y(), e.z());
          const uint64_t true_cost = to_goal[Linear(d, c)];
          if (true_cost != std::numeric_limits<uint64_t>::max()) {
            ASSERT_LE(h, true_cost) << "cell " << c.transpose();
          }
          for (int n = 0; n < 27; ++n) {
            const Eigen::Vector3i step(n % 3 - 1, n / 3 % 3 - 1, n / 9 - 1);
            const int axes = (step.array() != 0).count();
            if (axes == 0) continue;
            const Eigen::Vector3i f = e + step;
            const uint64_t cost = axes == 1 ? costs.axis1 : axes == 2 ? costs.axis2 : costs.axis3;
            ASSERT_LE(h, cost + OctileHeuristic(costs, f.x(), f.y(), f.z()));
          }
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomGridTest, ::testing::Range(1, 13));

TEST(GridAStarTest, HeuristicIsTheFreeSpaceCost) {
  const OccupancyGrid grid(kSmallRoom, {}, 1.0, 0.0);
  const Eigen::Vector3i start(2, 3, 1);
  const std::vector<uint64_t> dist = Dijkstra(grid, start, StepCosts::True());
  for (const Eigen::Vector3i& c :
       {Eigen::Vector3i(11, 4, 5), Eigen::Vector3i(0, 11, 3), Eigen::Vector3i(7, 7, 0)}) {
    const Eigen::Vector3i e = c - start;
    EXPECT_EQ(OctileHeuristic(StepCosts::True(), e.x(), e.y(), e.z()),
              dist[Linear(grid.dims(), c)]);
  }
  // sqrt 3 for a cube diagonal, to the unit's rounding.
  EXPECT_NEAR(OctileHeuristic(StepCosts::True(), 1, 1, 1) / double(kCostUnit), std::sqrt(3.0),
              1e-5);
}

TEST(GridAStarTest, SameInputSamePathAcrossSearchesAndInstances) {
  // An empty room has very many optimal paths: the tie-breaking alone picks one.
  const OccupancyGrid grid(kSmallRoom, RandomCellBoxes(12, 6, 0.1, 7), 1.0, 0.0);
  GridAStar a(grid), b(grid);
  const SearchResult first = a.Search({0, 0, 0}, {11, 11, 5}, StepCosts::True());
  a.Search({11, 11, 5}, {0, 0, 0}, StepCosts::Uniform());  // reused workspace in between
  const SearchResult again = a.Search({0, 0, 0}, {11, 11, 5}, StepCosts::True());
  const SearchResult other = b.Search({0, 0, 0}, {11, 11, 5}, StepCosts::True());
  ASSERT_TRUE(first.found);
  EXPECT_EQ(first.cells, again.cells);
  EXPECT_EQ(first.cells, other.cells);
  EXPECT_EQ(first.expanded, again.expanded);
}

TEST(GridAStarTest, WalledOffGoalIsNotFound) {
  // A full wall of unit boxes across y = 5.
  std::vector<Shape> wall;
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i < 12; ++i)
      wall.push_back(MakeBox("w", {i + 0.5, 5.5, k + 0.5}, {0.4, 0.4, 0.4}));
  }
  const OccupancyGrid grid(kSmallRoom, wall, 1.0, 0.0);
  GridAStar astar(grid);
  const SearchResult r = astar.Search({0, 0, 0}, {11, 11, 5}, StepCosts::True());
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.expanded, 12 * 5 * 6);  // every reachable cell, once
}

TEST(GridAStarTest, RejectsBlockedEndpointsAndInconsistentCosts) {
  const OccupancyGrid grid(kSmallRoom, {MakeBox("b", {3.5, 3.5, 3.5}, {0.4, 0.4, 0.4})}, 1.0, 0.0);
  GridAStar astar(grid);
  EXPECT_THROW(astar.Search({3, 3, 3}, {0, 0, 0}, StepCosts::True()), airpilot::BadInputError);
  EXPECT_THROW(astar.Search({0, 0, 0}, {12, 0, 0}, StepCosts::True()), airpilot::BadInputError);
  // Diagonals cheaper than straight moves would make the octile bound overestimate.
  EXPECT_THROW(astar.Search({0, 0, 0}, {5, 5, 5}, StepCosts{kCostUnit, kCostUnit / 2, kCostUnit}),
               airpilot::BadInputError);
}

}  // namespace
}  // namespace airpilot::planning
