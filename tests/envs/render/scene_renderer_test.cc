// Pixels of real renders of the tiny scene (and the Clover scene): where the drone, the target,
// the obstacle, the trail and the overlay appear, checked against the camera's projection.
#include "envs/render/scene_renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/drone_env.h"
#include "envs/render/render_trajectory.h"
#include "tests/envs/render/render_test_support.h"

namespace airpilot::render {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using testing::Centroid;
using testing::Frame;
using testing::IsBlue;
using testing::IsRed;
using testing::IsTargetGreen;
using testing::IsTrail;
using testing::Line;
using testing::Project;

class RenderTest : public airpilot::testing::MujocoTest {
 protected:
  RenderTest() : model_(testing::LoadTinyScene()) {
    params_ = testing::SmallParams();
    params_.width = 320;
    params_.height = 240;
  }
  Frame Render(TrajectoryRenderer& r, int k) {
    Frame f{r.params().width, r.params().height, std::vector<uint8_t>(r.frame_bytes())};
    r.Render(k, f.rgb.data());
    return f;
  }
  Vector2d Where(const TrajectoryRenderer& r, const Vector3d& p, int view = 0) {
    return Project(r.scene().scene(view), r.scene().viewport(view), r.params().height, p);
  }
  // Whether any pixel within `radius` of `at` matches.
  template <class Match>
  bool Near(const Frame& f, const Vector2d& at, int radius, Match match) {
    for (int dr = -radius; dr <= radius; ++dr) {
      for (int dc = -radius; dc <= radius; ++dc) {
        const int c = static_cast<int>(std::lround(at.x())) + dc;
        const int r = static_cast<int>(std::lround(at.y())) + dr;
        if (c >= 0 && r >= 0 && c < f.width && r < f.height && match(f.at(c, r))) return true;
      }
    }
    return false;
  }

  testing::TestModel model_;
  RenderParams params_;
};

Trajectory Hops() {
  Trajectory t = Line({0, 0, 1}, {0, 0, 1}, 3);
  t.samples[0].position = Vector3d(-1.5, 0, 0.8);
  t.samples[1].position = Vector3d(1.0, 0, 2.0);
  t.samples[2].position = Vector3d(0.5, 1.0, 1.2);
  for (auto& s : t.samples) s.target = Vector3d(-1, 0, 2.2);
  return t;
}

TEST_F(RenderTest, TheDroneAppearsWhereTheCameraProjectsIt) {
  const Trajectory run = Hops();
  params_.interpolation = "hold";
  TrajectoryRenderer r(*model_, {&run}, params_);
  ASSERT_EQ(r.frame_count(), 3);
  for (int k = 0; k < 3; ++k) {
    const Frame f = Render(r, k);
    int n = 0;
    const Vector2d seen = Centroid(f, IsRed, &n);
    const Vector2d expected = Where(r, run.samples[k].position);
    EXPECT_GT(n, 30) << k;
    EXPECT_LT((seen - expected).norm(), 1.5)
        << k << ": seen " << seen.transpose() << " expected " << expected.transpose();
  }
}

TEST_F(RenderTest, TheTargetMarkerAndTheObstacleShowTheirColours) {
  const Trajectory run = Hops();
  TrajectoryRenderer r(*model_, {&run}, params_);
  const Frame f = Render(r, 0);
  int n = 0;
  const Vector2d target = Centroid(f, IsTargetGreen, &n);
  EXPECT_GT(n, 10);
  EXPECT_LT((target - Where(r, run.samples[0].target)).norm(), 1.5) << target.transpose();
  // The obstacle's front face (y = 0.7) faces the camera.
  EXPECT_TRUE(IsBlue(f.at(static_cast<int>(Where(r, {2, 0.7, 0.4}).x()),
                          static_cast<int>(Where(r, {2, 0.7, 0.4}).y()))));
}

TEST_F(RenderTest, TheTrailRunsAlongThePathFlownSoFarAndNoFurther) {
  const Trajectory run = Line({-2, 0, 1}, {2, 0, 1}, 21);  // 0.2 m per sample
  for (bool trail : {true, false}) {
    params_.trail = trail;
    TrajectoryRenderer r(*model_, {&run}, params_);
    const Frame f = Render(r, 10);  // the drone at x = 0
    for (double x : {-1.6, -1.1, -0.5}) {
      EXPECT_EQ(Near(f, Where(r, {x, 0, 1}), 1, IsTrail), trail) << x;
    }
    for (double x : {0.6, 1.1, 1.6}) EXPECT_FALSE(Near(f, Where(r, {x, 0, 1}), 2, IsTrail)) << x;
  }
}

TEST_F(RenderTest, ThePlannedPathIsDrawnWhenAskedFor) {
  Trajectory run = Line({-2, 0, 1}, {2, 0, 1}, 5);
  run.planned_path = {Vector3d(-2, 0, 2.5), Vector3d(2, 0, 2.5)};
  auto magenta = [](const uint8_t* p) {
    return p[0] > 230 && p[1] > 30 && p[1] < 80 && p[2] > 190;
  };
  for (bool planned : {true, false}) {
    params_.planned_path = planned;
    TrajectoryRenderer r(*model_, {&run}, params_);
    const Frame f = Render(r, 0);
    EXPECT_EQ(Near(f, Where(r, {0.5, 0, 2.5}), 1, magenta), planned);
  }
}

TEST_F(RenderTest, TheOverlayIsTextAtTheTopOfEachView) {
  const Trajectory a = Hops();
  const Trajectory b = Line({1, 0, 2}, {1, 0, 2}, 3);
  for (int views : {1, 2}) {
    std::vector<const Trajectory*> runs = {&a, &b};
    runs.resize(views);
    params_.overlay = false;
    TrajectoryRenderer plain(*model_, runs, params_);
    const Frame without = Render(plain, 0);
    params_.overlay = true;
    TrajectoryRenderer text(*model_, runs, params_);
    const Frame with = Render(text, 0);
    std::vector<int> changed(views, 0);
    int elsewhere = 0;
    const int view_width = params_.width / views;
    for (int row = 0; row < params_.height; ++row) {
      for (int col = 0; col < params_.width; ++col) {
        if (std::equal(with.at(col, row), with.at(col, row) + 3, without.at(col, row))) continue;
        const int v = col / view_width;
        // mjr_overlay's box (a dark panel under five lines of text) stays in the top of its view.
        if (row < params_.height * 3 / 5) {
          ++changed[v];
        } else {
          ++elsewhere;
        }
      }
    }
    for (int v = 0; v < views; ++v) EXPECT_GT(changed[v], 100) << views << " view " << v;
    EXPECT_EQ(elsewhere, 0) << views;
  }
}

TEST_F(RenderTest, SideBySideShowsEachRunInItsOwnViewport) {
  const Trajectory left = Line({-1, 0, 1}, {-1, 0, 1}, 2, 25.0, "px4-default");
  const Trajectory right = Line({1, 0, 2}, {1, 0, 2}, 2, 25.0, "airpilot");
  TrajectoryRenderer r(*model_, {&left, &right}, params_);
  const Frame f = Render(r, 0);
  EXPECT_EQ(r.scene().viewport(0).width + r.scene().viewport(1).width, params_.width);
  for (int v = 0; v < 2; ++v) {
    const mjrRect rect = r.scene().viewport(v);
    int n = 0;
    const Vector2d seen = Centroid(f, IsRed, &n, rect.left, rect.left + rect.width);
    const Vector3d& p = (v == 0 ? left : right).samples[0].position;
    EXPECT_GT(n, 10) << v;
    EXPECT_LT((seen - Where(r, p, v)).norm(), 1.5) << v << ": " << seen.transpose();
  }
}

TEST_F(RenderTest, TheChaseCameraKeepsTheDroneInTheMiddle) {
  const Trajectory run = Hops();
  params_.camera = "chase";
  params_.interpolation = "hold";
  TrajectoryRenderer r(*model_, {&run}, params_);
  for (int k = 0; k < 3; ++k) {
    const Frame f = Render(r, k);
    int n = 0;
    const Vector2d seen = Centroid(f, IsRed, &n);
    EXPECT_GT(n, 100) << k;  // 2.5 m away: much larger than from the fixed camera
    EXPECT_LT((seen - Vector2d(params_.width / 2.0, params_.height / 2.0)).norm(), 1.5) << k;
  }
}

TEST_F(RenderTest, TheFreeCameraSitsWhereItsParamsPutIt) {
  const Trajectory run = Hops();
  params_.camera = "free";
  params_.free_lookat = {0.5, 0.5, 1.0};
  params_.free_distance = 5.0;
  params_.free_azimuth = 60.0;
  params_.free_elevation = -30.0;
  TrajectoryRenderer r(*model_, {&run}, params_);
  const Frame f = Render(r, 0);
  const mjvGLCamera c =
      mjv_averageCamera(&r.scene().scene(0).camera[0], &r.scene().scene(0).camera[1]);
  const double az = 60.0 * M_PI / 180, el = -30.0 * M_PI / 180;
  const Vector3d forward(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Vector3d expected = Vector3d(0.5, 0.5, 1.0) - 5.0 * forward;
  EXPECT_LT((Vector3d(c.pos[0], c.pos[1], c.pos[2]) - expected).norm(), 1e-4);
  int n = 0;
  const Vector2d seen = Centroid(f, IsRed, &n);
  EXPECT_GT(n, 10);
  EXPECT_LT((seen - Where(r, run.samples[0].position)).norm(), 1.5);
}

TEST_F(RenderTest, PaperQualityTurnsOnMultisamplingShadowsAndReflections) {
  const Trajectory run = Hops();
  params_.quality = "paper";
  TrajectoryRenderer r(*model_, {&run}, params_);
  EXPECT_GE(r.scene().model().vis.quality.offsamples, 1);
  EXPECT_TRUE(r.scene().scene(0).flags[mjRND_SHADOW]);
  EXPECT_TRUE(r.scene().scene(0).flags[mjRND_REFLECTION]);
  const Frame f = Render(r, 1);
  int n = 0;
  const Vector2d seen = Centroid(f, IsRed, &n);
  EXPECT_LT((seen - Where(r, run.samples[1].position)).norm(), 1.5);
  params_.quality = "fast";
  TrajectoryRenderer fast(*model_, {&run}, params_);
  EXPECT_EQ(fast.scene().model().vis.quality.offsamples, 0);
  EXPECT_FALSE(fast.scene().scene(0).flags[mjRND_SHADOW]);
  EXPECT_FALSE(fast.scene().scene(0).flags[mjRND_REFLECTION]);
}

// A flight of the real env, recorded with SampleOf and replayed: the rendered mjData holds the
// recorded positions bit for bit, and the recorded attitudes.
TEST_F(RenderTest, ReplayOfARecordedFlightReproducesItsPositionsExactly) {
  DroneEnv env(airpilot::testing::SharedScene(), airpilot::testing::TestConfig(), 7);
  std::vector<float> obs(env.observation_size());
  env.Reset(obs.data());
  Trajectory run;
  run.controller = "constant gains";
  const float action[3] = {0.5f, -1.0f, 0.0f};
  for (int i = 0; i < 30; ++i) {
    env.Step(action, obs.data());
    run.samples.push_back(SampleOf(env));
  }
  ASSERT_GT((run.samples.back().position - run.samples.front().position).norm(), 0.05);
  for (const char* interpolation : {"hold", "linear"}) {
    RenderParams p = testing::SmallParams();
    p.width = 64;
    p.height = 48;
    p.camera = "side";
    p.interpolation = interpolation;
    p.fps = 25.0;  // the agent rate: one frame per sample
    TrajectoryRenderer r(*airpilot::testing::SharedScene()->model(), {&run}, p);
    ASSERT_EQ(r.frame_count(), 30);
    std::vector<uint8_t> rgb(r.frame_bytes());
    const int body = r.scene().drone_body();
    for (int k = 0; k < r.frame_count(); ++k) {
      r.Render(k, rgb.data());
      const mjData& d = r.scene().data(0);
      const TrajectorySample& s = run.samples[k];
      for (int i = 0; i < 3; ++i) EXPECT_EQ(d.xpos[3 * body + i], s.position[i]) << k;
      const Eigen::Quaterniond q(d.xquat[4 * body], d.xquat[4 * body + 1], d.xquat[4 * body + 2],
                                 d.xquat[4 * body + 3]);
      EXPECT_LT(q.angularDistance(s.attitude), 1e-12) << k;
    }
  }
}

}  // namespace
}  // namespace airpilot::render
