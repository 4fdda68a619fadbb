#include "experiments/run/scene_obstacles.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>

namespace airpilot {
namespace {

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

Eigen::Vector3d RoomCorner(const mjModel* m, const char* name, const std::string& source) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (id < 0 || m->numeric_size[id] != 3) {
    throw ModelError(source + ": the scene has no <custom><numeric name=\"" + name +
                     "\" data=\"x y z\"/> (the corner of the room that missions plan in)");
  }
  const mjtNum* v = m->numeric_data + m->numeric_adr[id];
  const Eigen::Vector3d corner(v[0], v[1], v[2]);
  if (!corner.allFinite()) throw ModelError(source + ": numeric '" + name + "' is not finite");
  return corner;
}

}  // namespace

bool IsObstacleGeom(const mjModel* m, int id) {
  const char* name = mj_id2name(m, mjOBJ_GEOM, id);
  return name && std::strncmp(name, kObstaclePrefix, sizeof(kObstaclePrefix) - 1) == 0;
}

SceneObstacles ReadSceneObstacles(const mjModel* m, const std::string& source) {
  SceneObstacles scene;
  scene.room.min = RoomCorner(m, "room_min", source);
  scene.room.max = RoomCorner(m, "room_max", source);
  if (!(scene.room.max.array() > scene.room.min.array()).all()) {
    throw ModelError(source + ": room_max must exceed room_min on every axis");
  }
  // World poses of static geoms: kinematics of the default configuration is enough.
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(m));
  if (!data) throw ModelError(source + ": MuJoCo could not allocate the data");
  mj_kinematics(m, data.get());
  for (int g = 0; g < m->ngeom; ++g) {
    if (!IsObstacleGeom(m, g)) continue;
    const std::string name = mj_id2name(m, mjOBJ_GEOM, g);
    if (m->body_weldid[m->geom_bodyid[g]] != 0) {
      throw ModelError(source + ": obstacle geom '" + name +
                       "' must be fixed to the world (the planner plans around static obstacles)");
    }
    const Eigen::Vector3d pos(data->geom_xpos + 3 * g);
    const Eigen::Matrix3d rot =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->geom_xmat + 9 * g);
    const mjtNum* size = m->geom_size + 3 * g;
    planning::Shape s;
    switch (m->geom_type[g]) {
      case mjGEOM_BOX:
        s = planning::MakeBox(name, pos, {size[0], size[1], size[2]}, rot);
        break;
      case mjGEOM_CYLINDER:
        s = planning::MakeCylinder(name, pos, size[0], size[1], rot);
        break;
      case mjGEOM_SPHERE:
        s = planning::MakeSphere(name, pos, size[0]);
        break;
      case mjGEOM_CAPSULE:
        s = planning::MakeCapsule(name, pos, size[0], size[1], rot);
        break;
      default:
        throw ModelError(source + ": obstacle geom '" + name +
                         "' must be a box, cylinder, sphere or capsule (the shapes the planner "
                         "rasterises)");
    }
    scene.shapes.push_back(s);
    scene.geom_ids.push_back(g);
  }
  return scene;
}

ModelPtr LoadSceneModel(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ModelError(path + ": no such scene file");
  // The drone is not needed to plan: a room's "airframe.xml" (models/airframes/README.md) is an
  // empty model here.
  std::unique_ptr<mjVFS> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string empty = "<mujoco><worldbody/></mujoco>";  // an include needs an element
  if (mj_makeEmptyFileVFS(vfs.get(), kAirframeInclude, static_cast<int>(empty.size())) == 0) {
    const int index = mj_findFileVFS(vfs.get(), kAirframeInclude);
    std::copy(empty.begin(), empty.end(), static_cast<char*>(vfs->filedata[index]));
  }
  char error[1024] = "";
  ModelPtr model(mj_loadXML(path.c_str(), vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!model) throw ModelError(path + ": cannot load MJCF: " + std::string(error));
  return model;
}

}  // namespace airpilot
