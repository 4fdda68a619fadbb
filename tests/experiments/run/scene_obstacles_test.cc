// The bridge from MuJoCo scenes to planning shapes, and the shipped rooms: every room spans
// 0..10 x 0..10 x 0..3 m with its standard start and goal clear, and obstacles read back with
// MuJoCo's own poses and sizes; malformed obstacles are refused by name.
#include "experiments/run/scene_obstacles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "agents/planning/planner.h"
#include "experiments/config/airframe_loader.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

const char* kScenes[] = {"empty_lab", "pillars_boxes", "narrow_gap",
                         "forest",    "maze_window",   "dense_clutter"};

std::string ScenePath(const std::string& name) {
  return std::string(AIRPILOT_SOURCE_DIR) + "/models/scenes/" + name + ".xml";
}

std::string WriteScene(const std::string& name, const std::string& worldbody,
                       const std::string& custom =
                           "<numeric name=\"room_min\" data=\"0 0 0\"/>"
                           "<numeric name=\"room_max\" data=\"4 4 2\"/>") {
  const auto path = airpilot::testing::TestTempFolder() / (name + ".xml");
  std::ofstream(path) << "<mujoco><custom>" << custom << "</custom><worldbody>" << worldbody
                      << "</worldbody></mujoco>";
  return path.string();
}

template <class F>
std::string ModelErrorOf(F f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SceneObstaclesTest, ShippedRoomsSpanTheRoomAndKeepStartAndGoalClear) {
  for (const char* name : kScenes) {
    SCOPED_TRACE(name);
    const ModelPtr model = LoadSceneModel(ScenePath(name));
    // Each room flies an airframe: the env's loader accepts it with the Clover's.
    EXPECT_NO_THROW(QuadrotorModel(ScenePath(name), LoadAirframe(std::string(AIRPILOT_SOURCE_DIR) +
                                                                 "/models/airframes/clover4")));
    const SceneObstacles scene = ReadSceneObstacles(model.get(), ScenePath(name));
    EXPECT_EQ(scene.room.min, Eigen::Vector3d(0, 0, 0));
    EXPECT_EQ(scene.room.max, Eigen::Vector3d(10, 10, 3));
    EXPECT_EQ(scene.shapes.size() == 0, std::string(name) == "empty_lab");
    for (const planning::Shape& s : scene.shapes) {
      const Eigen::AlignedBox3d box = planning::WorldBounds(s);
      EXPECT_TRUE(Eigen::AlignedBox3d(scene.room.min, scene.room.max)
                      .contains(Eigen::AlignedBox3d(box.min() + Eigen::Vector3d::Constant(1e-9),
                                                    box.max() - Eigen::Vector3d::Constant(1e-9))))
          << s.name;
    }
    const planning::Planner planner(scene.room, scene.shapes, planning::PlannerParams{});
    EXPECT_NO_THROW(planner.CheckClear("start", {0.5, 0.5, 1.0}));
    EXPECT_NO_THROW(planner.CheckClear("goal", {9.5, 9.5, 1.5}));
  }
}

TEST(SceneObstaclesTest, ShapesCarryMujocoPosesAndSizes) {
  const std::string path = WriteScene(
      "poses",
      "<geom name=\"floor\" type=\"plane\" size=\"5 5 0.1\"/>"
      "<geom name=\"obstacle_box\" type=\"box\" pos=\"1 1 1\" size=\"0.5 0.2 0.3\" "
      "euler=\"0 0 90\"/>"
      "<geom name=\"obstacle_beam\" type=\"capsule\" fromto=\"2 1 1 2 3 1\" size=\"0.1\"/>"
      "<body pos=\"3 3 0\"><geom name=\"obstacle_post\" type=\"cylinder\" pos=\"0 0 1\" "
      "size=\"0.2 1\"/></body>"
      "<geom name=\"obstacle_ball\" type=\"sphere\" pos=\"1 3 1.5\" size=\"0.25\"/>");
  const ModelPtr model = LoadSceneModel(path);
  const SceneObstacles scene = ReadSceneObstacles(model.get(), path);
  ASSERT_EQ(scene.shapes.size(), 4u);  // the floor is not an obstacle
  auto shape = [&](const std::string& name) {
    for (const planning::Shape& s : scene.shapes) {
      if (s.name == name) return s;
    }
    ADD_FAILURE() << name;
    return planning::Shape{};
  };
  const planning::Shape box = shape("obstacle_box");
  EXPECT_EQ(box.type, planning::ShapeType::kBox);
  // Turned a quarter about z (MJCF angles are in degrees by default): 0.5 m half extent along
  // world y, 0.2 m along x.
  EXPECT_NEAR(planning::SignedDistance(box, {1, 1.6, 1}), 0.1, 1e-9);
  EXPECT_NEAR(planning::SignedDistance(box, {1.3, 1, 1}), 0.1, 1e-9);
  // fromto becomes a capsule along world y from y = 1 to 3.
  EXPECT_NEAR(planning::SignedDistance(shape("obstacle_beam"), {2, 3.5, 1}), 0.4, 1e-9);
  EXPECT_NEAR(planning::SignedDistance(shape("obstacle_beam"), {2.3, 2, 1}), 0.2, 1e-9);
  // A geom of a static child body, in world coordinates.
  EXPECT_NEAR(planning::SignedDistance(shape("obstacle_post"), {3.5, 3, 1}), 0.3, 1e-9);
  EXPECT_NEAR(planning::SignedDistance(shape("obstacle_ball"), {1, 3, 2}), 0.25, 1e-9);
  EXPECT_EQ(scene.room.max, Eigen::Vector3d(4, 4, 2));
  for (int g : scene.geom_ids) EXPECT_TRUE(IsObstacleGeom(model.get(), g));
}

TEST(SceneObstaclesTest, MalformedScenesAreRefusedByName) {
  std::string path =
      WriteScene("ellipsoid", "<geom name=\"obstacle_egg\" type=\"ellipsoid\" size=\"1 1 2\"/>");
  EXPECT_NE(ModelErrorOf([&] {
              ReadSceneObstacles(LoadSceneModel(path).get(), path);
            }).find("obstacle geom 'obstacle_egg' must be a box, cylinder, sphere or capsule"),
            std::string::npos);
  path = WriteScene("moving",
                    "<body><freejoint/><geom name=\"obstacle_crate\" type=\"box\" "
                    "size=\"0.1 0.1 0.1\"/></body>");
  EXPECT_NE(ModelErrorOf([&] {
              ReadSceneObstacles(LoadSceneModel(path).get(), path);
            }).find("'obstacle_crate' must be fixed to the world"),
            std::string::npos);
  path = WriteScene("no_room", "<geom name=\"obstacle_a\" type=\"sphere\" size=\"1\"/>",
                    "<numeric name=\"room_min\" data=\"0 0 0\"/>");
  EXPECT_NE(ModelErrorOf([&] {
              ReadSceneObstacles(LoadSceneModel(path).get(), path);
            }).find("numeric name=\"room_max\""),
            std::string::npos);
  EXPECT_NE(ModelErrorOf([] {
              LoadSceneModel("/nonexistent/room.xml");
            }).find("/nonexistent/room.xml: no such scene file"),
            std::string::npos);
}

}  // namespace
}  // namespace airpilot
