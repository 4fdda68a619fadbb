// The EGL backend, each case in a fresh process (MuJoCo 2.2 loads GL functions once per process,
// so EGL cannot follow the OSMesa renders of the other tests in one process).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include "envs/render/render_trajectory.h"
#include "tests/envs/render/render_test_support.h"

namespace airpilot::render {
namespace {

using testing::Line;

// 0 when EGL rendered the drone where it should be, or when EGL is not there and the error names
// the backend; anything else fails.
int RenderWithEgl() {
  testing::TestModel model = testing::LoadTinyScene();
  const Trajectory run = Line({0, 0, 1}, {0, 0, 1}, 1);
  RenderParams p = testing::SmallParams();
  p.backend = "egl";
  try {
    TrajectoryRenderer r(*model, {&run}, p);
    testing::Frame f{p.width, p.height, std::vector<uint8_t>(r.frame_bytes())};
    r.Render(0, f.rgb.data());
    int n = 0;
    const Eigen::Vector2d seen = testing::Centroid(f, testing::IsRed, &n);
    const Eigen::Vector2d expected = testing::Project(r.scene().scene(0), r.scene().viewport(0),
                                                      p.height, run.samples[0].position);
    std::cerr << "EGL renderer: " << r.scene().gl().renderer() << "\n";
    return n > 5 && (seen - expected).norm() < 1.5 ? 0 : 3;
  } catch (const std::runtime_error& e) {
    std::cerr << e.what() << "\n";
    return std::string(e.what()).find("render backend egl: ") == 0 ? 0 : 4;
  }
}

TEST(GlBackendDeathTest, EglRendersTheSceneOrSaysWhyNot) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // re-executes: a fresh process
  EXPECT_EXIT(std::exit(RenderWithEgl()), ::testing::ExitedWithCode(0),
              "EGL renderer: |render backend egl: ");
}

TEST(GlBackendDeathTest, OneProcessRendersWithOneBackend) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  auto second_backend_is_refused = [] {
    testing::TestModel model = testing::LoadTinyScene();
    const Trajectory run = Line({0, 0, 1}, {0, 0, 1}, 1);
    RenderParams p = testing::SmallParams();
    { TrajectoryRenderer first(*model, {&run}, p); }
    p.backend = "egl";
    try {
      TrajectoryRenderer second(*model, {&run}, p);
    } catch (const std::runtime_error& e) {
      std::cerr << e.what() << "\n";
      return std::string(e.what()).find("already rendered with osmesa") != std::string::npos ? 0
                                                                                             : 5;
    }
    return 6;
  };
  EXPECT_EXIT(std::exit(second_backend_is_refused()), ::testing::ExitedWithCode(0),
              "one backend per process");
}

}  // namespace
}  // namespace airpilot::render
