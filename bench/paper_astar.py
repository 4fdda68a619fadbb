#!/usr/bin/env python3
"""The paper's own 3D A* (AirPilot, section IV.B, Fig. 8), on the grid of bench/planning_bench.cc.

The search is Fig. 8 as printed: a dict of g scores, a dict of parents, Python's heapq of
(f, node) tuples, every move costing 1 ("Assuming uniform cost of 1"), the 27-connected points
less the point itself, no closed set (a node popped again is expanded again), and the goal test
on pop. Fig. 8 leaves heuristic() undefined; it is the Euclidean distance in cells here, the
usual choice (with uniform costs it overestimates, so the search is greedier than Dijkstra and
its path is not the shortest). Only the search is timed, as for the C++ planner.

The grid is built exactly as the C++ OccupancyGrid builds it (same formulas, same IEEE double
operations, so the same cells): a 10 x 10 x 3 m room at 0.05 m, 40 full-height pillars from the
formula below, obstacles and the room's faces inflated by drone radius 0.26 m + margin 0.1 m.
Both programs print the number of free cells and a checksum of them, to show it.

Usage: python3 bench/paper_astar.py [--json]
"""
import heapq
import json
import math
import sys
import time

ROOM_MIN = (0.0, 0.0, 0.0)
ROOM_MAX = (10.0, 10.0, 3.0)
RESOLUTION = 0.05
INFLATION = 0.26 + 0.1  # planner.drone_radius + planner.safety_margin
START = (0.42, 0.42, 0.42)
GOAL = (9.58, 9.58, 2.58)


def frac(v):
    return v - math.floor(v)


def pillars():
    """40 pillars from the plastic (R2) sequence: quasi-random, identical in both programs."""
    out = []
    for k in range(40):
        x = 1.0 + 8.0 * frac(0.5 + (k + 1) * 0.7548776662466927)
        y = 1.0 + 8.0 * frac(0.5 + (k + 1) * 0.5698402909980532)
        r = 0.15 + 0.10 * frac((k + 1) * 0.6180339887498949)
        out.append((x, y, r))
    return out


def dims():
    return tuple(max(1, math.ceil((ROOM_MAX[a] - ROOM_MIN[a]) / RESOLUTION - 1e-9))
                 for a in range(3))


def free_cells():
    """Free (i, j, k) cells. The pillars span floor to ceiling, so a column is blocked or not."""
    nx, ny, nz = dims()
    centre = [[ROOM_MIN[a] + (c + 0.5) * RESOLUTION for c in range(n)]
              for a, n in enumerate((nx, ny, nz))]
    axis_ok = [[c - ROOM_MIN[a] >= INFLATION and ROOM_MAX[a] - c >= INFLATION for c in centre[a]]
               for a in range(3)]
    columns = []
    for j in range(ny):
        for i in range(nx):
            if not (axis_ok[0][i] and axis_ok[1][j]):
                continue
            x, y = centre[0][i], centre[1][j]
            # Inside a pillar's height, a centre's signed distance to the cylinder is its
            # horizontal distance to the axis less the radius.
            if any(math.sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy)) - r <= INFLATION
                   for cx, cy, r in pillars()):
                continue
            columns.append((i, j))
    levels = [k for k in range(nz) if axis_ok[2][k]]
    return [(i, j, k) for k in levels for (i, j) in columns]


def cell_of(p):
    return tuple(int(math.floor((p[a] - ROOM_MIN[a]) / RESOLUTION)) for a in range(3))


# ---- Fig. 8, as printed (heuristic, neighbours and path reconstruction filled in) ----

def heuristic(a, b):
    return math.dist(a, b)


def get_neighbors(node, space):
    x, y, z = node
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                if dx == 0 and dy == 0 and dz == 0:
                    continue
                n = (x + dx, y + dy, z + dz)
                if n in space:
                    yield n


def reconstruct_path(came_from, current):
    path = [current]
    while current in came_from:
        current = came_from[current]
        path.append(current)
    return path[::-1]


expansions = 0


def a_star(start, goal, space):
    """A* algorithm implementation for 3D space with 27-connected points"""
    global expansions
    open_set = [(0, start)]  # Priority queue, (f_score, node)
    came_from = {}  # Track parent nodes
    g_score = {start: 0}  # Cost to reach a node
    f_score = {start: heuristic(start, goal)}  # Estimated total cost

    while open_set:
        current = heapq.heappop(open_set)[1]
        expansions += 1

        if current == goal:
            return reconstruct_path(came_from, current)

        for neighbor in get_neighbors(current, space):
            tentative_g_score = g_score[current] + 1  # Assuming uniform cost of 1
            if neighbor not in g_score or tentative_g_score < g_score[neighbor]:
                came_from[neighbor] = current
                g_score[neighbor] = tentative_g_score
                f_score[neighbor] = g_score[neighbor] + heuristic(neighbor, goal)
                heapq.heappush(open_set, (f_score[neighbor], neighbor))
    return None


def main():
    nx, ny, nz = dims()
    cells = free_cells()
    valid_points = set(cells)
    start, goal = cell_of(START), cell_of(GOAL)
    t0 = time.perf_counter()
    path = a_star(start, goal, valid_points)
    seconds = time.perf_counter() - t0
    if path is None:
        sys.exit("no path")
    length = sum(math.dist(a, b) for a, b in zip(path, path[1:])) * RESOLUTION
    result = {
        "grid": [nx, ny, nz],
        "free_cells": len(cells),
        "free_checksum": sum(i + nx * (j + ny * k) for i, j, k in cells),
        "start_cell": list(start),
        "goal_cell": list(goal),
        "seconds": seconds,
        "expansions": expansions,
        "steps": len(path) - 1,
        "path_length_m": length,
    }
    if "--json" in sys.argv:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k}: {v}")


if __name__ == "__main__":
    main()
