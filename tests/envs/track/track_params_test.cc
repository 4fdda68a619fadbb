// [track]'s checks: a non-positive period, laps or size, bad waypoints, and a reference that
// leaves the arena, each on the key that says what to change.
#include "envs/track/track_params.h"

#include <gtest/gtest.h>

namespace airpilot {
namespace {

std::vector<std::string> Keys(const std::vector<ParamError>& errors) {
  std::vector<std::string> keys;
  for (const ParamError& e : errors) keys.push_back(e.key);
  return keys;
}

TEST(TrackParamsTest, TheDefaultsAreValidInTheDefaultArena) {
  TrackParams t;
  EXPECT_TRUE(t.Validate(TaskParams{}).empty());
  t.shape = "circle";
  EXPECT_TRUE(t.Validate(TaskParams{}).empty());
  t.shape = "waypoints";
  EXPECT_TRUE(t.Validate(TaskParams{}).empty());
  EXPECT_TRUE(RangeErrorsOf(t).empty());
}

TEST(TrackParamsTest, ANonPositivePeriodOrLapsIsAnError) {
  for (double period : {0.0, -5.0}) {
    TrackParams t;
    t.period = period;
    EXPECT_EQ(Keys(t.Validate(TaskParams{})), std::vector<std::string>{"period"});
  }
  TrackParams t;
  t.laps = 0;
  EXPECT_EQ(Keys(t.Validate(TaskParams{})), std::vector<std::string>{"laps"});
  t = TrackParams{};
  t.size = 0;
  EXPECT_EQ(Keys(t.Validate(TaskParams{})), std::vector<std::string>{"size"});
}

TEST(TrackParamsTest, AReferenceLeavingTheArenaIsBlamedOnTheKeyThatPlacesIt) {
  TaskParams task;  // arena (-5, -5, 0) .. (15, 15, 6)
  TrackParams t;
  t.size = 6.0;  // the figure-eight reaches x = -6
  std::vector<ParamError> e = t.Validate(task);
  ASSERT_EQ(Keys(e), std::vector<std::string>{"size"});
  EXPECT_NE(e[0].message.find("leaves the arena"), std::string::npos) << e[0].message;
  EXPECT_NE(e[0].message.find("[-6, 6]"), std::string::npos) << e[0].message;
  EXPECT_NE(std::find(e[0].related.begin(), e[0].related.end(), "task.arena_min"),
            e[0].related.end());
  EXPECT_NE(std::find(e[0].related.begin(), e[0].related.end(), "center_x"), e[0].related.end());
  // The figure-eight is half as wide along y: size 6 fits when centred at x = 5.
  t.center_x = 5.0;
  EXPECT_TRUE(t.Validate(task).empty());
  // A circle of the same size does not fit along y.
  t.shape = "circle";
  e = t.Validate(task);
  ASSERT_EQ(Keys(e), std::vector<std::string>{"size"});
  EXPECT_NE(std::find(e[0].related.begin(), e[0].related.end(), "center_y"), e[0].related.end());
  t = TrackParams{};
  t.height = 6.0;  // on the arena's face: outside (strictly inside is required)
  EXPECT_EQ(Keys(t.Validate(task)), std::vector<std::string>{"height"});
  t = TrackParams{};
  task.arena_max = {1.5, 15, 6};  // a smaller arena moves the blame nowhere else
  EXPECT_EQ(Keys(t.Validate(task)), std::vector<std::string>{"size"});
}

TEST(TrackParamsTest, WaypointsMustParseAndStayInTheArena) {
  TrackParams t;
  t.shape = "waypoints";
  t.waypoints = "0 0 1; 1 1";
  std::vector<ParamError> e = t.Validate(TaskParams{});
  ASSERT_EQ(Keys(e), std::vector<std::string>{"waypoints"});
  EXPECT_NE(e[0].message.find("waypoint 2"), std::string::npos) << e[0].message;
  t.waypoints = "1 1 1; 1 1 1";
  EXPECT_EQ(Keys(t.Validate(TaskParams{})), std::vector<std::string>{"waypoints"});
  t.waypoints = "0 0 1; 0 0 7";
  e = t.Validate(TaskParams{});
  ASSERT_EQ(Keys(e), std::vector<std::string>{"waypoints"});
  EXPECT_NE(e[0].message.find("leaves the arena"), std::string::npos) << e[0].message;
  // Bad waypoint text is ignored while another shape is chosen.
  t.shape = "circle";
  EXPECT_TRUE(t.Validate(TaskParams{}).empty());
}

TEST(TrackParamsTest, ModesParseOnceAndTheEpisodeIsLapsTimesPeriod) {
  TrackParams t;
  EXPECT_EQ(t.ShapeKind(), PathShape::kFigureEight);
  EXPECT_EQ(t.RewardKind(), TrackRewardVariant::kTracking);
  t.shape = "circle";
  t.reward = "paper";
  EXPECT_EQ(t.ShapeKind(), PathShape::kCircle);
  EXPECT_EQ(t.RewardKind(), TrackRewardVariant::kPaper);
  EXPECT_EQ(t.Path().shape(), PathShape::kCircle);
  EXPECT_EQ(t.EpisodeSteps(25.0), 1000);  // 2 laps x 20 s x 25 Hz
  t.laps = 0.5;
  t.period = 1.02;
  EXPECT_EQ(t.EpisodeSteps(25.0), 13);  // 12.75 rounded up
}

}  // namespace
}  // namespace airpilot
