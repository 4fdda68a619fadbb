#include "agents/planning/grid_astar.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/errors.h"

namespace airpilot::planning {
namespace {

// g_parent: the direction above g (g < 2^56: at most 2^32 cells of under 2^17 units each).
constexpr int kParentShift = 56;
constexpr uint64_t kCostMask = (uint64_t{1} << kParentShift) - 1;

bool Bit(const uint64_t* bits, int64_t c) { return (bits[c >> 6] >> (c & 63)) & 1; }
void SetBit(uint64_t* bits, int64_t c) { bits[c >> 6] |= uint64_t{1} << (c & 63); }
void ClearBit(uint64_t* bits, int64_t c) { bits[c >> 6] &= ~(uint64_t{1} << (c & 63)); }

uint64_t CostOf(const StepCosts& c, int axes) {
  return axes == 1 ? c.axis1 : axes == 2 ? c.axis2 : c.axis3;
}

std::string CellText(const Eigen::Vector3i& c) {
  return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " + std::to_string(c.z()) +
         ")";
}

}  // namespace

uint64_t OctileHeuristic(const StepCosts& c, int dx, int dy, int dz) {
  uint64_t a = static_cast<uint64_t>(std::abs(dx)), b = static_cast<uint64_t>(std::abs(dy)),
           d = static_cast<uint64_t>(std::abs(dz));
  // Sort so that a >= b >= d.
  if (a < b) std::swap(a, b);
  if (b < d) std::swap(b, d);
  if (a < b) std::swap(a, b);
  return c.axis3 * d + c.axis2 * (b - d) + c.axis1 * (a - b);
}

GridAStar::GridAStar(const OccupancyGrid& grid)
    : grid_(grid), cells_(grid.padded_size()), head_(kBuckets, kNil), nonempty_(kBuckets / 64) {
  if (cells_ >= int64_t{kNil}) {
    throw BadInputError("planner: the grid has more cells than a 32-bit index holds");
  }
  // Uninitialised on purpose: pages are only touched (and made resident) where a search goes.
  nodes_ = PageBuffer<Node>(static_cast<size_t>(cells_));
  const int64_t words = (cells_ + 63) / 64;
  // One spare word: the row loads read up to eight bytes from a neighbour's byte.
  done_ = PageBuffer<uint64_t>(static_cast<size_t>(words + 1));
  done_[words] = 0;
  open_ = PageBuffer<uint64_t>(static_cast<size_t>(words));
  blocked_bits_.assign(static_cast<size_t>(words), 0);
  const uint8_t* blocked = grid.padded();
  for (int64_t c = 0; c < cells_; ++c) {
    if (blocked[c]) SetBit(blocked_bits_.data(), c);
  }
  int n = 0;
  // A fixed order of directions: part of what makes the result reproducible.
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        offset_[n] = dx + dy * grid.stride_y() + dz * grid.stride_z();
        delta_[n][0] = dx;
        delta_[n][1] = dy;
        delta_[n][2] = dz;
        axes_[n] = (dx != 0) + (dy != 0) + (dz != 0);
        const int row = (dz + 1) * 3 + (dy + 1);
        row_offset_[row] = dy * grid.stride_y() + dz * grid.stride_z();
        row_direction_[row][dx + 1] = n;
        row_mask_[row] |= 1u << (dx + 1);
        ++n;
      }
    }
  }
}

void GridAStar::Queue(uint32_t cell, uint64_t f) {
  const uint32_t b = static_cast<uint32_t>(f) & (kBuckets - 1);
  Node& node = nodes_[cell];
  node.prev = kNil;
  node.next = head_[b];
  if (node.next != kNil) nodes_[node.next].prev = cell;
  head_[b] = cell;
  SetBit(nonempty_.data(), b);
  ++queued_;
}

void GridAStar::Unqueue(uint32_t cell, uint64_t f) {
  const uint32_t b = static_cast<uint32_t>(f) & (kBuckets - 1);
  const Node& node = nodes_[cell];
  if (node.prev != kNil) {
    nodes_[node.prev].next = node.next;
  } else {
    head_[b] = node.next;
    if (node.next == kNil) ClearBit(nonempty_.data(), b);
  }
  if (node.next != kNil) nodes_[node.next].prev = node.prev;
  --queued_;
}

uint32_t GridAStar::PopMin() {
  // The first non-empty bucket at or after f_min's, around the ring.
  const uint32_t from = static_cast<uint32_t>(f_min_) & (kBuckets - 1);
  uint32_t word = from >> 6;
  uint64_t bits = nonempty_[word] & (~uint64_t{0} << (from & 63));
  while (bits == 0) {
    word = (word + 1) & (kBuckets / 64 - 1);
    bits = nonempty_[word];
  }
  const uint32_t b = (word << 6) | static_cast<uint32_t>(__builtin_ctzll(bits));
  // Buckets behind f_min's hold the f values past the ring's wrap.
  f_min_ += (b - from) & (kBuckets - 1);
  const uint32_t cell = head_[b];
  Unqueue(cell, f_min_);
  return cell;
}

SearchResult GridAStar::Search(const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                               const StepCosts& costs) {
  for (const Eigen::Vector3i* c : {&start, &goal}) {
    if (!grid_.Inside(*c) || grid_.Blocked(*c)) {
      throw BadInputError("planner: search endpoint " + CellText(*c) +
                          " is not a free cell of the grid");
    }
  }
  // The octile formula is the free-space shortest path, hence consistent, exactly when moves
  // along more axes cost more but never more than the moves they replace; the bucket ring
  // holds twice the largest step.
  const uint64_t c1 = costs.axis1, c2 = costs.axis2, c3 = costs.axis3;
  if (!(c1 > 0 && c1 <= c2 && c2 <= c3 && c2 <= 2 * c1 && c3 <= c1 + c2 && c1 + c3 <= 2 * c2 &&
        2 * c3 < kBuckets)) {
    throw BadInputError("planner: step costs do not make the octile heuristic consistent");
  }
  std::copy(blocked_bits_.begin(), blocked_bits_.end(), done_.get());
  std::fill_n(open_.get(), blocked_bits_.size(), 0);
  std::fill(head_.begin(), head_.end(), kNil);
  std::fill(nonempty_.begin(), nonempty_.end(), 0);
  queued_ = 0;
  uint64_t* const done = done_.get();
  uint64_t* const open = open_.get();
  Node* const nodes = nodes_.get();
  uint64_t step_cost[26];
  for (int d = 0; d < 26; ++d) step_cost[d] = CostOf(costs, axes_[d]);

  // 32-bit strides: cells fit 32 bits, and 32-bit division is the cheaper one.
  const uint32_t sy = static_cast<uint32_t>(grid_.stride_y());
  const uint32_t sz = static_cast<uint32_t>(grid_.stride_z());
  const int64_t s = grid_.Index(start.x(), start.y(), start.z());
  const int64_t t = grid_.Index(goal.x(), goal.y(), goal.z());
  // Padded coordinates of the goal, for the heuristic.
  const int tx = goal.x() + 1, ty = goal.y() + 1, tz = goal.z() + 1;

  SearchResult result;
  f_min_ = OctileHeuristic(costs, start.x() - goal.x(), start.y() - goal.y(), start.z() - goal.z());
  nodes[s].g_parent = 0;
  SetBit(open, s);
  Queue(static_cast<uint32_t>(s), f_min_);
  while (queued_ > 0) {
    const uint32_t cur = PopMin();
    SetBit(done, cur);
    ++result.expanded;
    if (cur == t) {
      result.found = true;
      break;
    }
    const uint32_t rest = cur % sz;
    const int cz = static_cast<int>(cur / sz), cy = static_cast<int>(rest / sy),
              cx = static_cast<int>(rest % sy);
    const uint64_t gc = nodes[cur].g_parent & kCostMask;
    // Nine rows of three neighbours along x: their three done bits come from one load, and a
    // row whose cells are all blocked or closed (most rows, inside the searched region) costs
    // nothing more.
    for (int row = 0; row < 9; ++row) {
      const int64_t first = cur + row_offset_[row] - 1;
      uint64_t word;
      std::memcpy(&word, reinterpret_cast<const uint8_t*>(done) + (first >> 3), sizeof(word));
      uint32_t todo = ~static_cast<uint32_t>(word >> (first & 7)) & row_mask_[row];
      while (todo) {
        const int dx = __builtin_ctz(todo);  // 0, 1, 2 for x - 1, x, x + 1
        todo &= todo - 1;
        const int d = row_direction_[row][dx];
        const uint32_t n = static_cast<uint32_t>(first + dx);
        const uint64_t ng = gc + step_cost[d];
        const bool reached = Bit(open, n);
        const uint64_t old_g = reached ? nodes[n].g_parent & kCostMask : 0;  // else unwritten
        if (reached && ng >= old_g) continue;
        const uint64_t h = OctileHeuristic(costs, cx + delta_[d][0] - tx, cy + delta_[d][1] - ty,
                                           cz + delta_[d][2] - tz);
        if (reached) {
          Unqueue(n, old_g + h);  // decrease-key: out of the old f's bucket
        } else {
          SetBit(open, n);
        }
        nodes[n].g_parent = (static_cast<uint64_t>(d) << kParentShift) | ng;
        Queue(n, ng + h);
      }
    }
  }
  if (!result.found) return result;
  result.cost = nodes[t].g_parent & kCostMask;
  for (int64_t c = t;; c -= offset_[nodes[c].g_parent >> kParentShift]) {
    result.cells.push_back(grid_.CellOfIndex(c));
    if (c == s) break;
  }
  std::reverse(result.cells.begin(), result.cells.end());
  return result;
}

}  // namespace airpilot::planning
