// OccupancyGrid: room bounds + obstacle shapes + resolution + inflation -> a voxel grid of cells
// whose centres a drone of that radius cannot occupy (inside an inflated shape, or nearer the
// walls, floor or ceiling than the inflation). Stored with a blocked one-cell border so that the
// search needs no bounds checks.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "agents/planning/shapes.h"
#include "common/errors.h"

namespace airpilot::planning {

struct Room {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // m, world ENU
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

// Cells of a room at a resolution; the last cell of an axis may reach past the room's maximum
// (its centre is then blocked by the bound rule unless the inflation is zero).
struct GridDims {
  int nx = 0, ny = 0, nz = 0;
  int64_t cells() const { return int64_t{nx} * ny * nz; }
  int64_t padded_cells() const { return int64_t{nx + 2} * (ny + 2) * (nz + 2); }
};

// Throws BadInputError for a room with max <= min or a resolution that is not positive.
GridDims DimsOf(const Room& room, double resolution);

class OccupancyGrid {
 public:
  // Each cell centre c is blocked when SignedDistance(shape, c) <= inflation for some shape, or
  // when c is nearer than `inflation` to a face of the room. The caller checks memory first
  // (PlanningMemoryBytes): this allocates padded_cells() bytes.
  OccupancyGrid(const Room& room, const std::vector<Shape>& shapes, double resolution,
                double inflation);

  const Room& room() const { return room_; }
  const GridDims& dims() const { return dims_; }
  double resolution() const { return resolution_; }
  double inflation() const { return inflation_; }

  // Unpadded cell coordinates (0 <= i < nx, ...).
  bool Blocked(int i, int j, int k) const { return blocked_[Index(i, j, k)] != 0; }
  bool Blocked(const Eigen::Vector3i& c) const { return Blocked(c.x(), c.y(), c.z()); }
  bool Inside(const Eigen::Vector3i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < dims_.nx && c.y() < dims_.ny &&
           c.z() < dims_.nz;
  }
  Eigen::Vector3d CellCenter(const Eigen::Vector3i& c) const {
    return room_.min + (c.cast<double>().array() + 0.5).matrix() * resolution_;
  }
  // The cell that holds p (floor of its offset from the room's minimum), possibly outside.
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const;
  // p in cell units: cell c spans [c, c + 1) per axis.
  Eigen::Vector3d ToGrid(const Eigen::Vector3d& p) const { return (p - room_.min) / resolution_; }
  int64_t free_cells() const { return free_cells_; }

  // Padded linear layout, for the search: index of unpadded (i, j, k); strides of one step in y
  // and z; one byte per cell, non-zero when blocked (the border is always blocked).
  int64_t Index(int i, int j, int k) const {
    return (int64_t{k} + 1) * stride_z_ + (int64_t{j} + 1) * stride_y_ + (i + 1);
  }
  int64_t stride_y() const { return stride_y_; }
  int64_t stride_z() const { return stride_z_; }
  const uint8_t* padded() const { return blocked_.data(); }
  int64_t padded_size() const { return static_cast<int64_t>(blocked_.size()); }
  // Unpadded coordinates of a padded index.
  Eigen::Vector3i CellOfIndex(int64_t index) const {
    const int64_t k = index / stride_z_, rest = index % stride_z_;
    return {static_cast<int>(rest % stride_y_) - 1, static_cast<int>(rest / stride_y_) - 1,
            static_cast<int>(k) - 1};
  }

 private:
  Room room_;
  GridDims dims_;
  double resolution_;
  double inflation_;
  int64_t stride_y_, stride_z_;
  int64_t free_cells_ = 0;
  std::vector<uint8_t> blocked_;
};

}  // namespace airpilot::planning
