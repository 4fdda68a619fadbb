// Planner benchmark (issue 6): the 10 x 10 x 3 m room at 5 cm (200 x 200 x 60 cells) with 40
// full-height pillars, planned corner to corner. bench/paper_astar.py runs the paper's Fig. 8
// Python A* on the same grid (same pillar formula, same inflation); both print the grid's free
// cells and checksum, the expansions and the path length, so that times and paths compare.
//
//   build/bin/planning_bench --benchmark_repetitions=20 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "agents/planning/planner.h"

namespace {

using airpilot::planning::Planner;
using airpilot::planning::PlannerParams;
using airpilot::planning::PlanResult;

const airpilot::planning::Room kRoom{{0, 0, 0}, {10, 10, 3}};
// Near the two far corners, just clear of the inflated walls, floor and ceiling.
const Eigen::Vector3d kStart(0.42, 0.42, 0.42), kGoal(9.58, 9.58, 2.58);

double Frac(double v) { return v - std::floor(v); }

// The plastic (R2) quasi-random sequence: 40 pillars spread over [1, 9] m, radius 0.15-0.25 m.
// bench/paper_astar.py has the same formula, operation for operation.
std::vector<airpilot::planning::Shape> Pillars() {
  std::vector<airpilot::planning::Shape> shapes;
  for (int k = 0; k < 40; ++k) {
    const double x = 1.0 + 8.0 * Frac(0.5 + (k + 1) * 0.7548776662466927);
    const double y = 1.0 + 8.0 * Frac(0.5 + (k + 1) * 0.5698402909980532);
    const double r = 0.15 + 0.10 * Frac((k + 1) * 0.6180339887498949);
    shapes.push_back(airpilot::planning::MakeCylinder("pillar", {x, y, 1.5}, r, 1.5));
  }
  return shapes;
}

PlannerParams Params(int64_t uniform) {
  PlannerParams p;  // 5 cm, drone radius 0.26 m + margin 0.1 m
  p.step_cost = uniform ? "uniform" : "true";
  return p;
}

void SetCounters(benchmark::State& state, const Planner& planner, const PlanResult& r) {
  const auto& g = planner.grid();
  double checksum = 0;  // sum of i + nx (j + ny k) over free cells, as paper_astar.py prints it
  for (int k = 0; k < g.dims().nz; ++k) {
    for (int j = 0; j < g.dims().ny; ++j) {
      for (int i = 0; i < g.dims().nx; ++i) {
        if (!g.Blocked(i, j, k)) checksum += i + g.dims().nx * (j + double(g.dims().ny) * k);
      }
    }
  }
  state.counters["expanded"] = static_cast<double>(r.expanded);
  state.counters["cost_cells"] = r.cost_cells;
  state.counters["grid_path_m"] = r.grid_length_m;
  state.counters["path_m"] = r.length_m;  // shortcut
  state.counters["free_cells"] = static_cast<double>(g.free_cells());
  state.counters["free_checksum"] = checksum;
  state.counters["memory_MB"] = planner.memory_bytes() / 1e6;
}

// Search, shortcut and waypoints on a built grid, the planner's workspace reused: what each
// further plan in the same room costs. Arg 0: true step costs; 1: uniform (Fig. 8's model).
void BM_PlanCornerToCorner(benchmark::State& state) {
  Planner planner(kRoom, Pillars(), Params(state.range(0)));
  PlanResult r;
  for (auto _ : state) {
    r = planner.Plan(kStart, kGoal);
    benchmark::DoNotOptimize(r.path.data());
  }
  SetCounters(state, planner, r);
}
BENCHMARK(BM_PlanCornerToCorner)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The inflated grid alone (rasterising 40 cylinders and the walls).
void BM_BuildGrid(benchmark::State& state) {
  for (auto _ : state) {
    Planner planner(kRoom, Pillars(), Params(0));
    benchmark::DoNotOptimize(planner.grid().free_cells());
  }
}
BENCHMARK(BM_BuildGrid)->Unit(benchmark::kMillisecond);

// A fresh planner and one plan: what `airpilot plan` pays (grid, first touch of the workspace).
void BM_BuildAndPlanOnce(benchmark::State& state) {
  for (auto _ : state) {
    Planner planner(kRoom, Pillars(), Params(0));
    const PlanResult r = planner.Plan(kStart, kGoal);
    benchmark::DoNotOptimize(r.path.data());
  }
}
BENCHMARK(BM_BuildAndPlanOnce)->Unit(benchmark::kMillisecond);

}  // namespace
