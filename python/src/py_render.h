// LiveRenderer: a DroneEnv as it is now (pose, target, the path flown since the last reset) ->
// the offscreen SceneRenderer of `airpilot render` -> one RGB frame (height, width, 3), top row
// first: Gymnasium's render_mode="rgb_array". The chase camera looks along the first leg's
// direction (fixed when the renderer is made, as a video's is).
#pragma once

#include <pybind11/numpy.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "envs/drone_env.h"
#include "envs/render/render_params.h"
#include "envs/render/scene_renderer.h"

namespace airpilot::python {

class LiveRenderer {
 public:
  explicit LiveRenderer(const render::RenderParams& params) : params_(params) {
    render::CheckRenderParams(params_);
  }
  void OnReset() { trail_.clear(); }
  void OnStep(const DroneEnv& env) { trail_.push_back(env.position()); }
  pybind11::array_t<uint8_t> Render(const DroneEnv& env);

 private:
  render::RenderParams params_;
  std::unique_ptr<render::SceneRenderer> scene_;  // made on the first frame (a GL context)
  std::vector<Eigen::Vector3d> trail_;
};

}  // namespace airpilot::python
