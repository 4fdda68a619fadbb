#include "agents/planning/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/errors.h"

namespace airpilot::planning {

GridDims DimsOf(const Room& room, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw BadInputError("planner: resolution must be positive and finite");
  }
  if (!room.min.allFinite() || !room.max.allFinite() ||
      !(room.max.array() > room.min.array()).all()) {
    throw BadInputError("planner: the room's maximum must exceed its minimum on every axis");
  }
  int n[3];
  for (int a = 0; a < 3; ++a) {
    // A hair below the exact quotient so that 10 m / 0.05 m is 200 cells, not 201.
    const double cells = std::ceil((room.max[a] - room.min[a]) / resolution - 1e-9);
    if (cells > 1e9) throw BadInputError("planner: too many cells along one axis");
    n[a] = std::max(1, static_cast<int>(cells));
  }
  return {n[0], n[1], n[2]};
}

OccupancyGrid::OccupancyGrid(const Room& room, const std::vector<Shape>& shapes, double resolution,
                             double inflation)
    : room_(room), dims_(DimsOf(room, resolution)), resolution_(resolution), inflation_(inflation) {
  if (!(inflation >= 0.0) || !std::isfinite(inflation)) {
    throw BadInputError("planner: inflation must be >= 0 and finite");
  }
  for (const Shape& s : shapes) CheckShape(s);
  stride_y_ = dims_.nx + 2;
  stride_z_ = stride_y_ * (dims_.ny + 2);
  blocked_.assign(static_cast<size_t>(dims_.padded_cells()), 1);

  // Walls, floor and ceiling: a cell is free when its centre keeps `inflation` from each face.
  auto axis_free = [&](int a, int n, std::vector<uint8_t>& ok) {
    ok.assign(n, 0);
    for (int c = 0; c < n; ++c) {
      const double centre = room_.min[a] + (c + 0.5) * resolution_;
      ok[c] = centre - room_.min[a] >= inflation_ && room_.max[a] - centre >= inflation_;
    }
  };
  std::vector<uint8_t> ok_x, ok_y, ok_z;
  axis_free(0, dims_.nx, ok_x);
  axis_free(1, dims_.ny, ok_y);
  axis_free(2, dims_.nz, ok_z);
  for (int k = 0; k < dims_.nz; ++k) {
    for (int j = 0; j < dims_.ny; ++j) {
      uint8_t* row = &blocked_[Index(0, j, k)];
      for (int i = 0; i < dims_.nx; ++i) row[i] = !(ok_x[i] && ok_y[j] && ok_z[k]);
    }
  }

  // Each shape only visits the cells of its inflated bounding box.
  for (const Shape& s : shapes) {
    Eigen::AlignedBox3d box = WorldBounds(s);
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(inflation_);
    const Eigen::Vector3d lo = ToGrid(box.min() - pad), hi = ToGrid(box.max() + pad);
    int from[3], to[3];
    const int n[3] = {dims_.nx, dims_.ny, dims_.nz};
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      // Cell c's centre is c + 0.5 in grid units: the cells whose centres lie in [lo, hi].
      from[a] = static_cast<int>(std::max(0.0, std::ceil(lo[a] - 0.5)));
      to[a] = static_cast<int>(std::min<double>(n[a] - 1, std::floor(hi[a] - 0.5)));
      empty = empty || from[a] > to[a];
    }
    if (empty) continue;
    for (int k = from[2]; k <= to[2]; ++k) {
      for (int j = from[1]; j <= to[1]; ++j) {
        uint8_t* row = &blocked_[Index(0, j, k)];
        for (int i = from[0]; i <= to[0]; ++i) {
          if (row[i]) continue;
          if (SignedDistance(s, CellCenter({i, j, k})) <= inflation_) row[i] = 1;
        }
      }
    }
  }
  for (int k = 0; k < dims_.nz; ++k) {
    for (int j = 0; j < dims_.ny; ++j) {
      const uint8_t* row = &blocked_[Index(0, j, k)];
      free_cells_ += std::count(row, row + dims_.nx, uint8_t{0});
    }
  }
}

Eigen::Vector3i OccupancyGrid::CellOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d g = ToGrid(p);
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) {
    // Clamped before the cast, so that far-away points stay representable (and outside).
    c[a] = static_cast<int>(std::floor(std::clamp(g[a], -2.0, 2e9)));
  }
  return c;
}

}  // namespace airpilot::planning
