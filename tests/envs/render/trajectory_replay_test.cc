#include "envs/render/trajectory_replay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/errors.h"
#include "envs/render/render_params.h"
#include "envs/render/render_trajectory.h"
#include "tests/envs/render/render_test_support.h"

namespace airpilot::render {
namespace {

using Eigen::Vector3d;
using testing::Line;

TEST(StateAtTest, HoldShowsTheLastSampleAtOrBeforeTheTimeExactly) {
  const Trajectory run = Line({0, 0, 1}, {1, 0, 1}, 11);  // 0.04 .. 0.44 s, 0.1 m apart
  EXPECT_EQ(StateAt(run, 0.0, false).position, run.samples[0].position);  // before the first
  EXPECT_EQ(StateAt(run, 0.13, false).sample, 2);                         // 0.12 <= t < 0.16
  EXPECT_EQ(StateAt(run, 0.13, false).position, run.samples[2].position);
  EXPECT_EQ(StateAt(run, 9.0, false).position, run.samples[10].position);  // after the last
}

TEST(StateAtTest, AFrameTimeWithinRoundingOfASampleShowsThatSample) {
  const Trajectory run = Line({0, 0, 1}, {1, 0, 1}, 11);
  for (int k = 0; k < 11; ++k) {
    // first + k / fps, as the frame plan computes it, against (k + 1) / 25 of the samples.
    const double t = run.samples[0].time_s + k / 25.0;
    EXPECT_EQ(StateAt(run, t, false).sample, k) << t;
    EXPECT_EQ(StateAt(run, t, true).position, run.samples[k].position) << t;
  }
}

TEST(StateAtTest, LinearInterpolatesPositionAndSlerpsAttitudeBetweenSamples) {
  Trajectory run = Line({0, 0, 1}, {1, 0, 1}, 2);
  run.samples[1].attitude = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
  const double mid = 0.5 * (run.samples[0].time_s + run.samples[1].time_s);
  const ReplayState s = StateAt(run, mid, true);
  EXPECT_NEAR((s.position - Vector3d(0.5, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.attitude.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitZ()))),
              0.0, 1e-9);
  EXPECT_EQ(s.target, run.samples[0].target);  // held, not blended
  EXPECT_EQ(StateAt(run, mid, false).position, run.samples[0].position);
}

TEST(CheckTrajectoryTest, NamesWhatIsMissingOrBroken) {
  auto message = [](const Trajectory& t) {
    try {
      CheckTrajectory(t, "left trajectory");
    } catch (const airpilot::BadInputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Trajectory empty;
  empty.controller = "px4-default";
  EXPECT_NE(message(empty).find("left trajectory (controller 'px4-default'): the trajectory has no "
                                "samples"),
            std::string::npos);
  Trajectory t = Line({0, 0, 1}, {1, 0, 1}, 5);
  t.samples[3].position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(t).find("sample 3 has a non-finite position"), std::string::npos);
  t = Line({0, 0, 1}, {1, 0, 1}, 5);
  t.samples[2].attitude.coeffs().setZero();
  EXPECT_NE(message(t).find("sample 2 has no valid attitude"), std::string::npos);
  t = Line({0, 0, 1}, {1, 0, 1}, 5);
  t.samples[4].time_s = 0.0;
  EXPECT_NE(message(t).find("sample 4 goes back in time"), std::string::npos);
  t = Line({0, 0, 1}, {1, 0, 1}, 5);
  t.planned_path = {Vector3d(0, 0, 1), Vector3d(0, std::nan(""), 1)};
  EXPECT_NE(message(t).find("planned path point 1"), std::string::npos);
  EXPECT_EQ(message(Line({0, 0, 1}, {1, 0, 1}, 5)), "no error");
}

TEST(TrajectoryReplayTest, TrailHoldsTheCornersOfThePathFlownUpToNow) {
  // Along x, a corner, along y, then 20 samples hovering: straight runs and the hover need no
  // trail points of their own.
  Trajectory run = Line({0, 0, 1}, {1, 0, 1}, 11);
  const Trajectory second = Line({1, 0, 1}, {1, 1, 1}, 11);
  for (int i = 1; i < 31; ++i) {
    TrajectorySample s = second.samples[std::min(i, 10)];
    s.time_s = run.samples.back().time_s + 0.04;
    run.samples.push_back(s);
  }
  TrajectoryReplay replay(run, true);
  replay.Seek(run.samples[4].time_s);
  ASSERT_EQ(replay.trail().size(), 1u);  // the start; the head (the drone) closes the polyline
  replay.Seek(run.samples[15].time_s);
  ASSERT_EQ(replay.trail().size(), 2u);
  EXPECT_EQ(replay.trail()[1], Vector3d(1, 0, 1));
  replay.Seek(run.samples.back().time_s);
  EXPECT_EQ(replay.trail().size(), 3u);
}

// Distance from p to the polyline through `points`.
double PolylineDistance(const Vector3d& p, const std::vector<Vector3d>& points) {
  double best = 1e300;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const Vector3d ab = points[i + 1] - points[i];
    const double t = std::clamp((p - points[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (points[i] + t * ab - p).norm());
  }
  return best;
}

TEST(SimplifyPathTest, KeepsEverySampleWithinTheToleranceWithFewPoints) {
  Trajectory arc;
  for (int i = 0; i < 1000; ++i) {  // a quarter circle of 3 m radius
    TrajectorySample s;
    const double a = 0.5 * M_PI * i / 999;
    s.position = Vector3d(3 * std::cos(a), 3 * std::sin(a), 1.5);
    arc.samples.push_back(s);
  }
  const std::vector<int> kept = SimplifyPath(arc.samples, 0.01);
  std::vector<Vector3d> points;
  for (int i : kept) points.push_back(arc.samples[i].position);
  EXPECT_EQ(kept.front(), 0);
  EXPECT_EQ(kept.back(), 999);
  EXPECT_LT(kept.size(), 40u);
  for (const TrajectorySample& s : arc.samples)
    EXPECT_LE(PolylineDistance(s.position, points), 0.01);
}

TEST(TrajectoryReplayTest, LongTrailsAreCappedInPoints) {
  const int n = 3 * TrajectoryReplay::kMaxTrailPoints;
  Trajectory zigzag = Line({0, 0, 1}, {0.1 * n, 0, 1}, n);
  for (int i = 0; i < n; ++i) zigzag.samples[i].position.y() = 0.05 * (i % 3);
  TrajectoryReplay replay(zigzag, true);
  replay.Seek(zigzag.samples.back().time_s);
  EXPECT_LE(static_cast<int>(replay.trail().size()), TrajectoryReplay::kMaxTrailPoints);
  EXPECT_GE(replay.trail().size(), 2u);
}

TEST(TrajectoryReplayTest, OverlayShowsTimeErrorSpeedGainsAndController) {
  Trajectory run = Line({0, 0, 1}, {3, 4, 1}, 2, 25.0, "airpilot");
  run.samples[0].velocity = Vector3d(0.3, 0.4, 0);
  TrajectoryReplay replay(run, false);
  replay.Seek(run.samples[0].time_s);
  EXPECT_STREQ(replay.overlay_titles(), "Time\nError\nSpeed\nKp Ki Kd\nController");
  EXPECT_STREQ(replay.overlay_values(), "0.04 s\n5.000 m\n0.50 m/s\n1.00 0.050 0.20\nairpilot");
}

TEST(TrajectoryReplayTest, TravelAzimuthLooksAlongTheFlight) {
  EXPECT_NEAR(TrajectoryReplay(Line({0, 0, 1}, {5, 5, 1.5}, 3), true).TravelAzimuth(0), 45.0, 1e-9);
  EXPECT_EQ(TrajectoryReplay(Line({0, 0, 1}, {0, 0, 2}, 3), true).TravelAzimuth(-130), -130);
}

TEST(PlanFramesTest, OneFramePerSampleAtTheAgentRateAndTheWindowCutsIt) {
  const Trajectory run = Line({0, 0, 1}, {1, 0, 1}, 25);  // 0.04 .. 1.00 s
  std::vector<TrajectoryReplay> replays;
  replays.emplace_back(run, true);
  RenderParams p;
  FramePlan plan = PlanFrames(replays, p);
  EXPECT_EQ(plan.count, 25);
  EXPECT_DOUBLE_EQ(plan.time(0), 0.04);
  p.fps = 50;
  EXPECT_EQ(PlanFrames(replays, p).count, 49);
  p.fps = 25;
  p.start_time = 0.5;
  p.end_time = 0.8;
  plan = PlanFrames(replays, p);
  EXPECT_DOUBLE_EQ(plan.time(0), 0.5);
  EXPECT_EQ(plan.count, 8);  // 0.50, 0.54, ..., 0.78
  p.start_time = 2.0;
  p.end_time = -1;
  EXPECT_THROW(PlanFrames(replays, p), airpilot::BadInputError);
}

TEST(PlanFramesTest, SideBySideCoversTheLongerRun) {
  const Trajectory a = Line({0, 0, 1}, {1, 0, 1}, 10);
  const Trajectory b = Line({0, 0, 1}, {1, 0, 1}, 30);
  std::vector<TrajectoryReplay> replays;
  replays.emplace_back(a, true);
  replays.emplace_back(b, true);
  EXPECT_EQ(PlanFrames(replays, RenderParams()).count, 30);
}

TEST(RenderParamsTest, DescribesEveryKeyWithItsRangeAndChecksCrossFieldRules) {
  RenderParams p;
  ParamList list;
  p.Describe(list);
  std::vector<std::string> keys;
  for (const Param& param : list.params()) keys.push_back(param.name);
  for (const char* key : {"width", "height", "fps", "camera", "quality", "start_time", "end_time",
                          "trail", "planned_path", "overlay", "free_lookat", "free_distance",
                          "free_azimuth", "free_elevation", "backend", "ffmpeg", "crf"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
  }
  EXPECT_NO_THROW(CheckRenderParams(p));
  p.end_time = 1.0;
  p.start_time = 2.0;
  p.quality = "cinema";
  try {
    CheckRenderParams(p);
    ADD_FAILURE() << "no error";
  } catch (const airpilot::BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("render.end_time"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("render.quality"), std::string::npos) << e.what();
  }
  p = RenderParams();
  p.fps = 0;
  EXPECT_THROW(CheckRenderParams(p), airpilot::BadInputError);
}

}  // namespace
}  // namespace airpilot::render
