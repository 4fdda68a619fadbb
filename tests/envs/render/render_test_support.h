// Render test support: the tiny scene, trajectories built in code, the projection of a world
// point by a rendered scene's camera, and colour masks of frames.
#pragma once

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "envs/render/render_params.h"
#include "envs/trajectory.h"
#include "tests/envs/mujoco_test_support.h"

namespace airpilot::render::testing {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using TestModel = std::unique_ptr<mjModel, ModelDeleter>;

inline TestModel LoadTinyScene() {
  char error[1000] = "";
  const std::string path = airpilot::testing::SourcePath("tests/data/render/tiny_scene.xml");
  TestModel m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  EXPECT_TRUE(m) << error;
  return m;
}

// Samples at (i + 1) / rate s (what DroneEnv's clock gives), moving from `from` to `to`.
inline Trajectory Line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int samples,
                       double rate_hz = 25.0, const std::string& controller = "test-pid") {
  Trajectory t;
  t.controller = controller;
  for (int i = 0; i < samples; ++i) {
    TrajectorySample s;
    const double a = samples > 1 ? static_cast<double>(i) / (samples - 1) : 0.0;
    s.time_s = (i + 1) / rate_hz;
    s.position = from + a * (to - from);
    s.velocity = (to - from) * rate_hz / std::max(1, samples - 1);
    s.target = to;
    s.gains = Eigen::Vector3d(1.0, 0.05, 0.2);
    t.samples.push_back(s);
  }
  return t;
}

// Small frames: the tests run under ASan on llvmpipe too.
inline RenderParams SmallParams() {
  RenderParams p;
  p.width = 160;
  p.height = 120;
  p.camera = "front";
  p.overlay = false;
  return p;
}

// Column and row (from the top of a frame `frame_height` high) where world point `p` appears in
// viewport `rect`, from the scene's OpenGL camera exactly as mjr_render sets up its frustum.
inline Eigen::Vector2d Project(const mjvScene& scene, const mjrRect& rect, int frame_height,
                               const Eigen::Vector3d& p) {
  const mjvGLCamera c = mjv_averageCamera(&scene.camera[0], &scene.camera[1]);
  const Eigen::Vector3d pos(c.pos[0], c.pos[1], c.pos[2]);
  const Eigen::Vector3d forward(c.forward[0], c.forward[1], c.forward[2]);
  const Eigen::Vector3d up(c.up[0], c.up[1], c.up[2]);
  const Eigen::Vector3d right = forward.cross(up);
  const Eigen::Vector3d v = p - pos;
  const double depth = v.dot(forward);
  const double xn = v.dot(right) * c.frustum_near / depth;  // on the near plane
  const double yn = v.dot(up) * c.frustum_near / depth;
  const double half_height = 0.5 * (c.frustum_top - c.frustum_bottom);
  const double half_width = half_height * rect.width / rect.height;
  const double col =
      rect.left + (xn - (c.frustum_center - half_width)) / (2 * half_width) * rect.width;
  const double from_bottom =
      rect.bottom + (yn - c.frustum_bottom) / (2 * half_height) * rect.height;
  return {col, frame_height - from_bottom};
}

struct Frame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  const uint8_t* at(int col, int row) const { return &rgb[(row * width + col) * 3]; }
};

// Mean column and row of the pixels for which `match` holds inside the columns [lo, hi); count
// in `n`.
template <class Match>
Eigen::Vector2d Centroid(const Frame& f, Match match, int* n, int lo = 0, int hi = -1) {
  if (hi < 0) hi = f.width;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  *n = 0;
  for (int row = 0; row < f.height; ++row) {
    for (int col = lo; col < hi; ++col) {
      if (match(f.at(col, row))) {
        sum += Eigen::Vector2d(col, row);
        ++*n;
      }
    }
  }
  return *n > 0 ? Eigen::Vector2d(sum / *n) : Eigen::Vector2d(-1, -1);
}

inline bool IsRed(const uint8_t* p) { return p[0] > 90 && p[1] < 40 && p[2] < 40; }
inline bool IsBlue(const uint8_t* p) { return p[2] > 90 && p[0] < 40 && p[1] < 40; }
inline bool IsTargetGreen(const uint8_t* p) {
  return p[1] > 120 && p[1] > 2 * p[0] && p[1] > 2 * p[2];
}
// The trail is drawn unlit, so its pixels carry kTrailRgba itself.
inline bool IsTrail(const uint8_t* p) {
  return p[0] > 230 && p[1] > 170 && p[1] < 215 && p[2] < 30;
}

// An empty directory for this test's outputs, removed when the test ends.
inline std::filesystem::path TestDir() {
  const std::filesystem::path dir = airpilot::testing::TestTempFolder() / "render";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::vector<std::string> Listing(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace airpilot::render::testing
