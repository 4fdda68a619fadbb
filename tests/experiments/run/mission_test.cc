// Missions in MuJoCo: a PID baseline flies the planned waypoints of each shipped room to the
// goal without touching an obstacle, records the flight with its planned path, and a flight
// through an obstacle is reported as a contact with that obstacle.
#include "experiments/run/mission.h"

#include <gtest/gtest.h>

#include "experiments/config/config_loader.h"
#include "experiments/config/controllers.h"
#include "experiments/run/baselines.h"

namespace airpilot {
namespace {

const Eigen::Vector3d kStart(0.5, 0.5, 1.0), kGoal(9.5, 9.5, 1.5);

struct MissionSetup {
  MissionConfig config;
  std::shared_ptr<const QuadrotorModel> model;
  std::string path;
};

MissionSetup Load(const std::string& scene, const std::string& controller,
                  std::vector<std::string> sets = {}) {
  MissionSetup s;
  s.path = ResolveScenePath("models/scenes/" + scene + ".xml");
  sets.push_back("model.path=\"" + s.path + "\"");
  sets.push_back("task.action_mode=" + FindController(controller).action_mode);
  auto cache = std::make_shared<ModelCache>();
  std::vector<config::Section> sections = MissionSections(s.config, cache);
  config::LoadConfig("", sets, sections);
  s.model = LoadModel(s.config.run.env, cache);
  return s;
}

MissionResult Fly(const MissionSetup& s, const std::string& controller, const ScenePlan& plan) {
  const ControllerFactory factory =
      MakeBaseline(controller, s.model, s.config.run.env, s.config.run.baselines);
  const std::unique_ptr<agents::Controller> c = factory();
  return FlyMission(s.model, s.config.run.env, s.config.mission, plan.scene, plan.plan, *c, 0);
}

struct Case {
  const char* scene;
  const char* controller;
  const char* setpoints;
};

class MissionTest : public ::testing::TestWithParam<Case> {};

TEST_P(MissionTest, ReachesTheGoalWithoutObstacleContacts) {
  const Case c = GetParam();
  const MissionSetup s =
      Load(c.scene, c.controller, {std::string("mission.setpoints=") + c.setpoints});
  const ScenePlan plan = PlanInScene(s.model->model(), s.path, s.config.planner, kStart, kGoal);
  const MissionResult r = Fly(s, c.controller, plan);
  EXPECT_TRUE(r.reached_goal);
  EXPECT_EQ(r.obstacle_contacts, 0) << (r.obstacles_touched.empty() ? "" : r.obstacles_touched[0]);
  EXPECT_FALSE(r.crashed);
  EXPECT_FALSE(r.out_of_bounds);
  // Close to the planned polyline all the way (the inflation's margin is 0.1 m).
  EXPECT_LT(r.max_path_error_m, 0.1);
  EXPECT_LT(r.mean_path_error_m, r.max_path_error_m + 1e-12);
  EXPECT_GT(r.time_s, 0.0);
  EXPECT_LE(r.time_s, r.flight_s);
  EXPECT_GE(r.flown_m, (kGoal - kStart).norm() - s.config.run.env.task.tolerance);
  // The recorded flight: the planned path, the start, and the goal at the end.
  const Trajectory& t = r.trajectory;
  EXPECT_EQ(t.controller, c.controller);
  EXPECT_EQ(t.planned_path, plan.plan.path);
  EXPECT_LT((t.samples.front().position - kStart).norm(), 1e-9);
  EXPECT_LT((t.samples.back().position - kGoal).norm(), s.config.run.env.task.tolerance);
  EXPECT_EQ(t.samples.back().target, kGoal);
  EXPECT_NEAR(t.samples.back().time_s, r.flight_s, 1e-9);
  // One leg per waypoint flown to, in order, their steps adding up to the flight's; the last
  // settled at the goal.
  ASSERT_EQ(r.legs.size(), static_cast<size_t>(r.setpoints_sent + 1));
  double flown_s = 0;
  for (size_t i = 0; i < r.legs.size(); ++i) {
    EXPECT_EQ(r.legs[i].target, plan.plan.waypoints[i + 1]) << i;
    flown_s += r.legs[i].duration_s;
  }
  EXPECT_NEAR(flown_s, r.flight_s, 1e-6);
  EXPECT_TRUE(r.legs.back().settled);
  EXPECT_EQ(r.legs.back().target, kGoal);
}

INSTANTIATE_TEST_SUITE_P(Scenes, MissionTest,
                         ::testing::Values(Case{"empty_lab", "fixed-pid", "reach"},
                                           Case{"pillars_boxes", "px4-default", "reach"},
                                           Case{"narrow_gap", "fixed-pid", "reach"},
                                           Case{"forest", "px4-default", "reach"},
                                           Case{"narrow_gap", "px4-default", "timed"}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.scene) + "_" + info.param.setpoints;
                         });

TEST(MissionContactTest, AFlightThroughAnObstacleIsReportedAsItsContact) {
  const MissionSetup s = Load("pillars_boxes", "px4-default");
  ScenePlan plan = PlanInScene(s.model->model(), s.path, s.config.planner, kStart, kGoal);
  // Not the plan: straight through obstacle_pillar_1 at (2.5, 2.0).
  plan.plan.path = {kStart, {4.5, 3.5, 1.0}};
  plan.plan.waypoints = planning::Waypoints(plan.plan.path, 0.5);
  const MissionResult r = Fly(s, "px4-default", plan);
  EXPECT_FALSE(r.reached_goal);
  EXPECT_TRUE(r.crashed);
  ASSERT_GE(r.obstacle_contacts, 1);
  EXPECT_EQ(r.obstacles_touched.front(), "obstacle_pillar_1");
}

}  // namespace
}  // namespace airpilot
