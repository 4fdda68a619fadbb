// `airpilot plan` and `airpilot mission` as a user runs them: the JSON of a plan, a mission's
// report, and every kind of bad input refused with exit code 2, a message naming the place and
// nothing flown.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/airpilot_command.h"

namespace {

using airpilot::testing::Airpilot;
using airpilot::testing::CommandRun;
using airpilot::testing::Sh;

const std::string kForest = std::string(AIRPILOT_SOURCE_DIR) + "/models/scenes/forest.xml";

void ExpectBadInput(const std::string& args, const std::string& message) {
  const CommandRun r = airpilot::testing::ExpectBadInput(args, {message});
  // Nothing planned or flown is reported.
  EXPECT_EQ(r.output.find("flew it"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\"path\""), std::string::npos) << r.output;
}

TEST(PlanCommandTest, JsonHasThePathItsLengthAndTheSearch) {
  const CommandRun r = Airpilot("plan --scene " + kForest + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"\"path\":[[0.5,0.5,1]", "\"length_m\":", "\"plan_ms\":", "\"expanded\":",
                          "\"waypoints\":", "\"grid\":[200,200,60]"}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  }
  EXPECT_NE(r.output.find("[9.5,9.5,1.5]]"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.front(), '{');
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1);  // one line, one object
}

TEST(PlanCommandTest, ResolutionAndRelativeScenePaths) {
  const CommandRun r = Airpilot(
      "plan --scene models/scenes/narrow_gap.xml --resolution 0.1 --json "
      "--set planner.safety_margin=0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"grid\":[100,100,30]"), std::string::npos) << r.output;
}

TEST(PlanCommandTest, BadInputIsExitTwoWithTheReason) {
  const std::string plan = "plan --scene " + kForest;
  ExpectBadInput("plan --scene /nonexistent/room.xml",
                 "--scene /nonexistent/room.xml: no such file");
  ExpectBadInput(plan + " --start 7.58,7.83,1",
                 "start (7.58, 7.83, 1) is inside obstacle 'obstacle_tree_01'");
  ExpectBadInput(plan + " --goal 7.4,7.83,1.5",
                 "goal (7.4, 7.83, 1.5) is inside the inflation of obstacle 'obstacle_tree_01'");
  ExpectBadInput(plan + " --start -1,0.5,1", "start (-1, 0.5, 1) is outside the room");
  ExpectBadInput(plan + " --goal 9.5,9.5,3.5", "goal (9.5, 9.5, 3.5) is outside the room");
  ExpectBadInput(plan + " --goal 9.5,9.5,0.2", "from the floor");
  ExpectBadInput(plan + " --resolution 0.002 --set planner.safety_margin=0.1",
                 "over the limit of 512 MB (planner.max_memory_mb");
  ExpectBadInput(plan + " --set planner.max_memory_mb=10", "over the limit of 10 MB");
  ExpectBadInput(plan + " --set planner.resolution=0.3", "planner.safety_margin");
  // A window too small for a drone inflated by 0.56 m: no path.
  ExpectBadInput(
      "plan --scene models/scenes/narrow_gap.xml --start 1,1,1.5 --goal 9,9,1.5 "
      "--set planner.safety_margin=0.3",
      "no collision-free path from start (1, 1, 1.5) to goal (9, 9, 1.5)");
  // A scene without the room's numerics.
  ExpectBadInput("plan --scene models/airframes/clover4/scene.xml", "numeric name=\"room_min\"");
}

TEST(MissionCommandTest, FliesTheEmptyLabAndReportsAsJson) {
  const CommandRun r =
      Airpilot("mission --scene models/scenes/empty_lab.xml --controller px4-default --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key :
       {"\"reached_goal\":true", "\"collisions\":0", "\"obstacles_touched\":[]",
        "\"mean_path_error_m\":", "\"max_path_error_m\":", "\"time_s\":", "\"plan_ms\":"}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  }
}

TEST(MissionCommandTest, BadInputIsExitTwoAndNothingIsFlown) {
  const std::string mission = "mission --controller fixed-pid --scene " + kForest;
  ExpectBadInput("mission --controller fixed-pid --scene nope.xml",
                 "--scene nope.xml: no such file");
  ExpectBadInput(mission + " --start 7.58,7.83,1", "inside obstacle 'obstacle_tree_01'");
  ExpectBadInput(mission + " --goal 10.5,9.5,1.5", "goal (10.5, 9.5, 1.5) is outside the room");
  ExpectBadInput(mission + " --set planner.resolution=0.004 --set planner.safety_margin=0.1",
                 "planner.max_memory_mb");
  ExpectBadInput(
      "mission --controller fixed-pid --scene models/scenes/narrow_gap.xml "
      "--start 1,1,1.5 --goal 9,9,1.5 --set planner.safety_margin=0.3",
      "no collision-free path");
  ExpectBadInput("mission --scene " + kForest + " --controller airpilot", "needs --checkpoint");
  // The Clover's own scene has no room to plan in.
  ExpectBadInput("mission --controller fixed-pid --scene models/airframes/clover4/scene.xml",
                 "room_min");
}

}  // namespace
