// GridAStar: occupancy grid + start and goal cells + step costs -> the cheapest 26-connected
// path of free cells (A* with the octile heuristic, exact integer costs, deterministic ties).
// The workspace (per-cell cost, parent and queue links, bit sets) is allocated once and reused.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "agents/planning/occupancy_grid.h"
#include "agents/planning/page_buffer.h"
#include "common/errors.h"

namespace airpilot::planning {

// Costs of a move that changes one, two or three coordinates, in integer units of kCostUnit per
// cell: sums are exact, so equal-cost paths tie exactly and results are reproducible anywhere.
inline constexpr uint64_t kCostUnit = 65536;
struct StepCosts {
  uint64_t axis1 = kCostUnit, axis2 = kCostUnit, axis3 = kCostUnit;
  // 1, sqrt 2, sqrt 3 cells, rounded to the unit (relative error below 4e-6).
  static StepCosts True() { return {kCostUnit, 92682, 113512}; }
  // The paper's Fig. 8: every move costs one.
  static StepCosts Uniform() { return {kCostUnit, kCostUnit, kCostUnit}; }
};

// The cost of the cheapest obstacle-free path over the displacement (octile distance in 3D):
// as many three-axis moves as the smallest offset allows, then two-axis, then one-axis moves.
// Never more than the true cost with obstacles, and consistent (h(a) <= step(a, b) + h(b)).
uint64_t OctileHeuristic(const StepCosts& costs, int dx, int dy, int dz);

struct SearchResult {
  bool found = false;
  std::vector<Eigen::Vector3i> cells;  // start .. goal, unpadded coordinates
  uint64_t cost = 0;                   // in StepCosts units (divide by kCostUnit for cells)
  int64_t expanded = 0;                // cells taken off the open list (each exactly once)
};

class GridAStar {
 public:
  // Bytes of workspace per padded cell: cost, parent and queue links (16), and the blocked,
  // closed and open bits (rounded up to a byte). Only touched where a search reaches.
  static constexpr int64_t kBytesPerCell = 16 + 1;
  // The open list's ring of buckets: a head per bucket and a bit per bucket (about 1 MB).
  static constexpr int kBucketBits = 18;  // > 2 x (2^17 - 1), the largest step cost allowed
  static constexpr uint32_t kBuckets = 1u << kBucketBits;
  static constexpr int64_t kFixedBytes = int64_t{kBuckets} * 4 + kBuckets / 8;

  // Keeps a reference to `grid`, which must outlive this; throws BadInputError if the
  // padded grid has more cells than a 32-bit index holds.
  explicit GridAStar(const OccupancyGrid& grid);

  // Start and goal must be free cells of the grid, and the costs ordered so that the octile
  // heuristic is consistent (BadInputError otherwise). Of open cells with equal
  // f = g + h the one queued last is expanded first (depth first along A*'s plateaus of equal
  // f, which keeps a 3D search from flooding them); cells are queued in a fixed order of
  // directions, so equal inputs give equal paths.
  SearchResult Search(const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                      const StepCosts& costs);

 private:
  // The open list is a bucket queue with one bucket per f value, modulo kBuckets: a consistent
  // heuristic keeps every queued f within [f_min, f_min + 2 x the largest step cost], so a ring
  // of more buckets than that never mixes two f values. Buckets are intrusive doubly linked
  // lists through the nodes: O(1) push, pop and decrease-key, no allocation, at most one entry
  // per cell.
  static constexpr uint32_t kNil = 0xffffffffu;
  struct Node {
    uint64_t g_parent;    // direction 0..25 of the move that reached the cell << 56 | g
    uint32_t prev, next;  // neighbours in the cell's bucket while it is open
  };
  void Queue(uint32_t cell, uint64_t f);
  void Unqueue(uint32_t cell, uint64_t f);
  uint32_t PopMin();  // the queue must not be empty

  const OccupancyGrid& grid_;
  int64_t cells_;
  // Blocked or closed, one bit per cell: the test most neighbours fail, from a set small enough
  // for the cache (a byte per cell of a 2.5M-cell grid is not).
  std::vector<uint64_t> blocked_bits_;
  // On 2 MB pages where the kernel allows: a search that floods the grid touches tens of MB at
  // random, and 4 kB pages cost it a fault per page on first touch and a TLB miss per step.
  PageBuffer<uint64_t> done_;
  PageBuffer<uint64_t> open_;       // reached in this search: the node is valid
  PageBuffer<Node> nodes_;          // uninitialised until reached
  std::vector<uint32_t> head_;      // first cell of each bucket, kNil when empty
  std::vector<uint64_t> nonempty_;  // one bit per bucket
  uint64_t f_min_ = 0;              // f of the last popped cell: no queued f is below it
  int64_t queued_ = 0;
  int64_t offset_[26];
  int delta_[26][3];
  int axes_[26];  // coordinates the move changes (1, 2 or 3)
  // The directions as nine rows (dz, dy) of three cells along x (the middle row has two).
  int64_t row_offset_[9] = {};
  int row_direction_[9][3] = {};
  uint32_t row_mask_[9] = {};
};

}  // namespace airpilot::planning
