// Test support for the planner: random obstacle fields on small grids, and a plain Dijkstra
// over the same 26-connected cells and step costs to hold A* against.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include "agents/planning/grid_astar.h"
#include "agents/planning/occupancy_grid.h"
#include "agents/planning/shapes.h"

namespace airpilot::planning::testing {

// A room of n x n x nz one-metre cells with about `density` of them blocked by unit boxes
// (inflation 0 blocks exactly the boxes' cells), start and goal corners left free.
inline std::vector<Shape> RandomCellBoxes(int n, int nz, double density, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Shape> shapes;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const bool corner = (i + j + k == 0) || (i == n - 1 && j == n - 1 && k == nz - 1);
        if (corner || u(rng) >= density) continue;
        shapes.push_back(MakeBox("box", {i + 0.5, j + 0.5, k + 0.5}, {0.4, 0.4, 0.4}));
      }
    }
  }
  return shapes;
}

inline int64_t Linear(const GridDims& d, const Eigen::Vector3i& c) {
  return c.x() + int64_t{d.nx} * (c.y() + int64_t{d.ny} * c.z());
}

// Dijkstra from `source` over free cells: the cost to every cell (max for unreachable ones).
inline std::vector<uint64_t> Dijkstra(const OccupancyGrid& grid, const Eigen::Vector3i& source,
                                      const StepCosts& costs) {
  const GridDims& d = grid.dims();
  const uint64_t kInf = std::numeric_limits<uint64_t>::max();
  std::vector<uint64_t> dist(static_cast<size_t>(d.cells()), kInf);
  using Item = std::pair<uint64_t, int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[Linear(d, source)] = 0;
  queue.push({0, Linear(d, source)});
  while (!queue.empty()) {
    const auto [cost, idx] = queue.top();
    queue.pop();
    if (cost > dist[idx]) continue;
    const Eigen::Vector3i c(static_cast<int>(idx % d.nx), static_cast<int>(idx / d.nx % d.ny),
                            static_cast<int>(idx / d.nx / d.ny));
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int axes = (dx != 0) + (dy != 0) + (dz != 0);
          if (axes == 0) continue;
          const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          if (!grid.Inside(n) || grid.Blocked(n)) continue;
          const uint64_t step = axes == 1 ? costs.axis1 : axes == 2 ? costs.axis2 : costs.axis3;
          const int64_t ni = Linear(d, n);
          if (cost + step < dist[ni]) {
            dist[ni] = cost + step;
            queue.push({dist[ni], ni});
          }
        }
      }
    }
  }
  return dist;
}

}  // namespace airpilot::planning::testing
