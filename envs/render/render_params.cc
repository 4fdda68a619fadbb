#include "envs/render/render_params.h"

#include <stdexcept>

#include "common/errors.h"

namespace airpilot::render {

void RenderParams::Describe(ParamList& p) {
  p.Add("width", width, "px", 16, 32768,
        "frame width (side by side: the two runs share it); even for MP4 (yuv420p); at most the "
        "backend's OpenGL limit");
  p.Add("height", height, "px", 16, 32768, "frame height; even for MP4; at most the GL limit");
  p.Add("fps", fps, "1/s", 1, 240, "frames per second of trajectory time (and of the video)");
  p.Add("camera", camera,
        "chase (follows the drone from behind its direction of travel), free (free_* pose) or the "
        "name of a <camera> in the model (scene.xml: overview, side)");
  p.AddChoice("quality", quality, {"fast", "paper"},
              "fast: no multisampling, shadows or reflections; paper: 4x multisampling, shadows "
              "and floor reflections (about 5x slower on llvmpipe)");
  p.Add("start_time", start_time, "s", 0, 1e7, "trajectory time of the first frame");
  p.Add("end_time", end_time, "s", -1, 1e7,
        "trajectory time of the last frame; negative: the end of the (longer) trajectory");
  p.AddChoice("interpolation", interpolation, {"linear", "hold"},
              "pose between samples: linear (position lerp, attitude slerp) or hold (the last "
              "sample at or before the frame's time, exactly as recorded)");
  p.Add("trail", trail, "draw the path flown so far");
  p.Add("planned_path", planned_path, "draw the planner's path where the trajectory has one");
  p.Add("overlay", overlay, "text: time, position error, speed, Kp/Ki/Kd, controller");
  p.Add("free_lookat", free_lookat, "m", -1e4, 1e4, "ENU point the free camera looks at");
  p.Add("free_distance", free_distance, "m", 0.01, 1e4, "free camera: distance to free_lookat");
  p.Add("free_azimuth", free_azimuth, "deg", -360, 360, "free camera: azimuth about world z");
  p.Add("free_elevation", free_elevation, "deg", -89, 89,
        "free camera: elevation (< 0 looks down)");
  p.Add("chase_distance", chase_distance, "m", 0.1, 1e3, "chase camera: distance to the drone");
  p.Add("chase_elevation", chase_elevation, "deg", -89, 89, "chase camera: elevation");
  p.AddChoice("backend", backend, {"osmesa", "egl"},
              "OpenGL: osmesa (software llvmpipe, always there) or egl (a GPU; libEGL is opened at "
              "run time). One backend per process");
  p.Add("ffmpeg", ffmpeg, "MP4 encoder program: a path, or a name looked up in PATH");
  p.Add("crf", crf, "", 0, 51, "x264 constant rate factor: 0 lossless, 23 default, 51 worst");
  p.AddChoice("x264_preset", x264_preset,
              {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower",
               "veryslow"},
              "x264 speed preset (docs/rendering.md has the measured rates)");
}

std::vector<ParamError> RenderParams::Validate() const {
  std::vector<ParamError> errors;
  if (end_time >= 0 && end_time < start_time) {
    errors.push_back(
        {"end_time", "must be >= start_time (or negative for the end)", {"start_time"}});
  }
  if (camera.empty()) errors.push_back({"camera", "must name a camera"});
  if (ffmpeg.empty()) errors.push_back({"ffmpeg", "must name the ffmpeg program"});
  return errors;
}

void CheckRenderParams(const RenderParams& params) {
  std::vector<ParamError> errors = RangeErrorsOf(params);
  for (ParamError& e : params.Validate()) errors.push_back(std::move(e));
  if (errors.empty()) return;
  std::string message;
  for (const ParamError& e : errors) {
    message += (message.empty() ? "" : "; ") + ("render." + e.key + ": " + e.message);
  }
  throw BadInputError(message);
}

}  // namespace airpilot::render
