// Scene obstacles: a compiled MuJoCo scene -> its room (numerics room_min, room_max) and its
// obstacle geoms (named kObstaclePrefix...) as plain planning shapes in world coordinates. The
// bridge that lets the planner (agents/, no MuJoCo) see a scene.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "agents/planning/occupancy_grid.h"
#include "agents/planning/shapes.h"
#include "envs/quadrotor_model.h"

namespace airpilot {

inline constexpr char kObstaclePrefix[] = "obstacle_";

struct SceneObstacles {
  planning::Room room;
  std::vector<planning::Shape> shapes;  // one per obstacle geom, in geom order
  std::vector<int> geom_ids;            // the MuJoCo geom of each shape
};

// Throws ModelError naming `source` (the file, for messages) and the element when the room
// numerics are missing or malformed, or an obstacle geom is not a box, cylinder, sphere or
// capsule, or is not fixed to the world.
SceneObstacles ReadSceneObstacles(const mjModel* model, const std::string& source);

// Loads an MJCF file (any scene, with or without the Clover); ModelError naming the file.
ModelPtr LoadSceneModel(const std::string& path);

// Whether geom `id` is one of the scene's obstacles (by name prefix).
bool IsObstacleGeom(const mjModel* model, int id);

}  // namespace airpilot
