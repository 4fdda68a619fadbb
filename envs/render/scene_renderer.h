// SceneRenderer: read-only mjModel + RenderParams -> its own model copy (offscreen buffer sized to
// the frame), one mjData per view posed from recorded states (mj_kinematics, never mj_step),
// decorations added to the mjvScene, mjr_render + mjr_overlay per viewport -> RGB frame (top row
// first, or bottom row first for the writers, which flip while writing).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/errors.h"
#include "envs/render/gl_context.h"
#include "envs/render/render_params.h"

namespace airpilot::render {

// Decoration colours (RGBA): the trail and the markers are drawn unlit (lines) or bright
// (emissive spheres), so tests can find them by colour.
inline constexpr float kTrailRgba[4] = {1.0f, 0.75f, 0.0f, 1.0f};
inline constexpr float kPlannedPathRgba[4] = {1.0f, 0.2f, 0.85f, 1.0f};
inline constexpr float kTargetRgba[4] = {0.1f, 0.9f, 0.2f, 1.0f};
inline constexpr double kTargetRadius = 0.06;  // m

// What one view shows besides the model: all in world ENU metres.
struct ViewContent {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  std::span<const Eigen::Vector3d> trail;    // polyline flown so far, oldest first
  std::span<const Eigen::Vector3d> planned;  // planner's polyline
  const Eigen::Vector3d* target = nullptr;   // marker; nullptr: none
  const char* overlay_titles = nullptr;      // newline-separated; nullptr: no overlay
  const char* overlay_values = nullptr;
};

class SceneRenderer {
 public:
  // `views` viewports side by side (1 or 2), each `params.width / views` wide. `chase_azimuth`
  // (deg, one per view) is the direction the chase camera looks along. Throws
  // BadInputError for a model without a free joint 'root', an unknown camera or a frame
  // beyond the GL limit (std::logic_error for a views count or azimuth list that break the
  // contract above), std::runtime_error when no GL context can be made.
  SceneRenderer(const mjModel& model, const RenderParams& params, int views,
                std::span<const double> chase_azimuth);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Poses view `view`'s drone and renders the view (model, decorations, overlay) into its
  // viewport of the offscreen buffer.
  void RenderView(int view, const ViewContent& content);
  // Reads the whole frame back into `rgb` (width * height * 3 bytes), top row first, or as
  // OpenGL holds it (bottom row first, no extra pass) with `bottom_up`.
  void ReadFrame(uint8_t* rgb, bool bottom_up = false);

  int width() const { return width_; }
  int height() const { return height_; }
  int views() const { return views_; }
  mjrRect viewport(int view) const;
  // The view's state after its last RenderView (qpos set, kinematics run).
  const mjData& data(int view) const { return *data_[view]; }
  // The view's scene after its last RenderView: its cameras give the projection.
  const mjvScene& scene(int view) const { return scene_[view]; }
  const mjModel& model() const { return *model_; }
  int drone_body() const { return body_; }
  const GlContext& gl() const { return *gl_; }

 private:
  void AddPolyline(mjvScene& scene, std::span<const Eigen::Vector3d> points,
                   const Eigen::Vector3d* head, const float rgba[4]);
  void AddSphere(mjvScene& scene, const Eigen::Vector3d& center, double radius,
                 const float rgba[4]);

  int width_, height_, views_;
  std::unique_ptr<GlContext> gl_;
  mjModel* model_ = nullptr;  // our copy: offwidth/offheight/offsamples set for this frame size
  int body_ = -1, qpos_adr_ = -1;
  std::vector<mjData*> data_;
  std::vector<mjvScene> scene_;
  std::vector<mjvCamera> camera_;
  std::vector<bool> chase_;
  mjvOption option_;
  mjrContext context_;
  float line_width_ = 2.0f;       // px
  std::vector<uint8_t> scratch_;  // bottom-up frame for top-down reads, made on first use
};

}  // namespace airpilot::render
