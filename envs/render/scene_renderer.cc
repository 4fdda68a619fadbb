#include "envs/render/scene_renderer.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "common/errors.h"

namespace airpilot::render {
namespace {

// Room for our decorations beyond what mjv_updateScene adds: trail and planned-path segments
// (the trail is thinned to at most this many points), the target marker.
constexpr int kDecorGeoms = 4200;

std::string CameraNames(const mjModel& m) {
  std::string names = "chase, free";
  for (int i = 0; i < m.ncam; ++i) names += std::string(", ") + mj_id2name(&m, mjOBJ_CAMERA, i);
  return names;
}

int FontScale(int height) {
  if (height <= 400) return mjFONTSCALE_100;
  if (height <= 800) return mjFONTSCALE_150;
  return mjFONTSCALE_200;
}

}  // namespace

SceneRenderer::SceneRenderer(const mjModel& model, const RenderParams& params, int views,
                             std::span<const double> chase_azimuth)
    : width_(params.width), height_(params.height), views_(views) {
  if (views < 1 || views > 2) throw std::logic_error("a frame holds 1 or 2 views");
  if (static_cast<int>(chase_azimuth.size()) != views) {
    throw std::logic_error("one chase azimuth per view");
  }
  const int joint = mj_name2id(&model, mjOBJ_JOINT, "root");
  if (joint < 0 || model.jnt_type[joint] != mjJNT_FREE) {
    throw BadInputError("the model has no free joint 'root' (the drone's) to replay");
  }
  const std::string& cam = params.camera;
  const int fixed_camera = mj_name2id(&model, mjOBJ_CAMERA, cam.c_str());
  if (cam != "chase" && cam != "free" && fixed_camera < 0) {
    throw BadInputError("render.camera: unknown camera '" + cam +
                        "'; one of: " + CameraNames(model));
  }

  gl_ = GlContext::Create(params.backend);
  const int limit = gl_->limits().max_size();
  if (width_ > limit || height_ > limit) {
    throw BadInputError("render.width x height " + std::to_string(width_) + "x" +
                        std::to_string(height_) + " exceeds the OpenGL limit " +
                        std::to_string(limit) + " px of backend " + params.backend);
  }

  model_ = mj_copyModel(nullptr, &model);
  if (model_ == nullptr) throw std::runtime_error("mj_copyModel failed");
  // MuJoCo sizes its offscreen buffer from the model when the context is made.
  model_->vis.global.offwidth = width_;
  model_->vis.global.offheight = height_;
  model_->vis.quality.offsamples = params.paper() ? std::min(4, gl_->limits().max_samples) : 0;
  // A shadow map beyond the texture limit would be a MuJoCo error, which exits the process.
  model_->vis.quality.shadowsize =
      std::min(model_->vis.quality.shadowsize, gl_->limits().max_texture_size);
  body_ = model_->jnt_bodyid[joint];
  qpos_adr_ = model_->jnt_qposadr[joint];

  mjv_defaultOption(&option_);
  // Sites (IMU, rotor points) are bookkeeping, not part of the picture.
  std::fill(std::begin(option_.sitegroup), std::end(option_.sitegroup), 0);

  const int maxgeom =
      model_->ngeom + model_->nsite + model_->nbody + model_->njnt + 100 + kDecorGeoms;
  scene_.resize(views);
  camera_.resize(views);
  chase_.resize(views);
  for (int v = 0; v < views; ++v) {
    data_.push_back(mj_makeData(model_));
    if (data_.back() == nullptr) throw std::runtime_error("mj_makeData failed");
    mjv_defaultScene(&scene_[v]);
    mjv_makeScene(model_, &scene_[v], maxgeom);
    scene_[v].flags[mjRND_SHADOW] = params.paper();
    scene_[v].flags[mjRND_REFLECTION] = params.paper();

    mjvCamera& c = camera_[v];
    mjv_defaultFreeCamera(model_, &c);
    chase_[v] = cam == "chase";
    if (cam == "chase") {
      c.type = mjCAMERA_FREE;  // lookat follows the drone; tracking would need subtree_com
      c.distance = params.chase_distance;
      c.azimuth = chase_azimuth[v];
      c.elevation = params.chase_elevation;
    } else if (cam == "free") {
      c.type = mjCAMERA_FREE;
      for (int i = 0; i < 3; ++i) c.lookat[i] = params.free_lookat[i];
      c.distance = params.free_distance;
      c.azimuth = params.free_azimuth;
      c.elevation = params.free_elevation;
    } else {
      c.type = mjCAMERA_FIXED;
      c.fixedcamid = fixed_camera;
    }
  }
  mjr_defaultContext(&context_);
  mjr_makeContext(model_, &context_, FontScale(height_));
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("render backend " + params.backend +
                             ": MuJoCo could not make its offscreen framebuffer");
  }
  line_width_ = std::max(2.0f, static_cast<float>(height_) / 240.0f);
}

SceneRenderer::~SceneRenderer() {
  if (gl_) {
    gl_->MakeCurrent();
    mjr_freeContext(&context_);
  }
  for (mjvScene& s : scene_) mjv_freeScene(&s);
  for (mjData* d : data_) mj_deleteData(d);
  if (model_ != nullptr) mj_deleteModel(model_);
}

mjrRect SceneRenderer::viewport(int view) const {
  const int w = width_ / views_;
  // The last view takes the odd pixel column, so the frame is covered.
  return {view * w, 0, view == views_ - 1 ? width_ - view * w : w, height_};
}

void SceneRenderer::RenderView(int view, const ViewContent& content) {
  gl_->MakeCurrent();
  mjData* d = data_[view];
  mjtNum* q = d->qpos + qpos_adr_;
  for (int i = 0; i < 3; ++i) q[i] = content.position[i];
  q[3] = content.attitude.w();
  q[4] = content.attitude.x();
  q[5] = content.attitude.y();
  q[6] = content.attitude.z();
  // Poses only: positions and frames of bodies, geoms, cameras and lights. mj_forward would add
  // dynamics the picture does not show.
  mj_kinematics(model_, d);
  mj_camlight(model_, d);

  mjvCamera& cam = camera_[view];
  if (chase_[view]) {
    for (int i = 0; i < 3; ++i) cam.lookat[i] = d->xpos[3 * body_ + i];
  }
  mjvScene& scene = scene_[view];
  mjv_updateScene(model_, d, &option_, nullptr, &cam, mjCAT_ALL, &scene);
  AddPolyline(scene, content.planned, nullptr, kPlannedPathRgba);
  AddPolyline(scene, content.trail, &content.position, kTrailRgba);
  if (content.target != nullptr) AddSphere(scene, *content.target, kTargetRadius, kTargetRgba);

  const mjrRect rect = viewport(view);
  mjr_render(rect, &scene, &context_);
  if (content.overlay_titles != nullptr) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, rect, content.overlay_titles, content.overlay_values,
                &context_);
  }
}

void SceneRenderer::ReadFrame(uint8_t* rgb, bool bottom_up) {
  gl_->MakeCurrent();
  if (bottom_up) {
    mjr_readPixels(rgb, nullptr, {0, 0, width_, height_}, &context_);
    return;
  }
  if (scratch_.empty()) scratch_.resize(static_cast<size_t>(width_) * height_ * 3);
  mjr_readPixels(scratch_.data(), nullptr, {0, 0, width_, height_}, &context_);
  // GL's rows run bottom-up; one pass of row copies flips them into the caller's buffer.
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb + row * y, scratch_.data() + row * (height_ - 1 - y), row);
  }
}

void SceneRenderer::AddPolyline(mjvScene& scene, std::span<const Eigen::Vector3d> points,
                                const Eigen::Vector3d* head, const float rgba[4]) {
  auto segment = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    if (scene.ngeom >= scene.maxgeom) return;
    mjvGeom* g = scene.geoms + scene.ngeom;
    mjv_initGeom(g, mjGEOM_LINE, nullptr, nullptr, nullptr, rgba);
    mjv_makeConnector(g, mjGEOM_LINE, line_width_, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
    g->category = mjCAT_DECOR;
    ++scene.ngeom;
  };
  for (size_t i = 0; i + 1 < points.size(); ++i) segment(points[i], points[i + 1]);
  if (head != nullptr && !points.empty()) segment(points.back(), *head);
}

void SceneRenderer::AddSphere(mjvScene& scene, const Eigen::Vector3d& center, double radius,
                              const float rgba[4]) {
  if (scene.ngeom >= scene.maxgeom) return;
  const mjtNum size[3] = {radius, radius, radius};
  const mjtNum pos[3] = {center.x(), center.y(), center.z()};
  mjvGeom* g = scene.geoms + scene.ngeom;
  mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
  g->category = mjCAT_DECOR;
  g->emission = 0.4f;  // bright in any light, so the marker reads as its colour
  g->specular = 0.0f;
  ++scene.ngeom;
}

}  // namespace airpilot::render
