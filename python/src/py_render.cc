#include "py_render.h"

#include <cmath>

namespace airpilot::python {

pybind11::array_t<uint8_t> LiveRenderer::Render(const DroneEnv& env) {
  const Eigen::Vector3d position = env.position();
  const Eigen::Vector3d target = env.target();
  if (!scene_) {
    const Eigen::Vector3d d = target - position;
    const double azimuth = d.head<2>().norm() < 0.1 ? env.mj_model()->vis.global.azimuth
                                                    : std::atan2(d.y(), d.x()) * 180.0 / M_PI;
    scene_ = std::make_unique<render::SceneRenderer>(*env.mj_model(), params_, 1,
                                                     std::vector<double>{azimuth});
  }
  render::ViewContent content;
  content.position = position;
  content.attitude = env.attitude();
  if (params_.trail) content.trail = trail_;
  content.target = &target;
  scene_->RenderView(0, content);
  pybind11::array_t<uint8_t> frame({scene_->height(), scene_->width(), 3});
  scene_->ReadFrame(frame.mutable_data());
  return frame;
}

}  // namespace airpilot::python
