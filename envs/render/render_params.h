// RenderParams: what a video of stored trajectories looks like under [render]: size, rate, camera,
// quality preset, time window, decorations, GL backend and the encoder's settings.
#pragma once

#include <string>
#include <vector>

#include "common/errors.h"
#include "common/params.h"

namespace airpilot::render {

struct RenderParams {
  int width = 1280;              // px, the whole frame (side by side: each run gets half of it)
  int height = 720;              // px
  double fps = 25.0;             // frames per second of trajectory time (25: one per agent step)
  std::string camera = "chase";  // chase | free | a <camera> of the model (scene: overview, side)
  std::string quality = "fast";  // fast: no multisampling, shadows, reflections; paper: all three
  double start_time = 0.0;       // s of trajectory time, first frame
  double end_time = -1.0;        // s of trajectory time, last frame; < 0: the trajectory's end
  std::string interpolation = "linear";     // linear | hold: how frames between samples are posed
  bool trail = true;                        // the path flown so far
  bool planned_path = true;                 // the planner's path, where the trajectory has one
  bool overlay = true;                      // time, position error, speed, gains, controller
  Vec3Param free_lookat = {2.5, 2.5, 1.0};  // m, ENU: point the free camera looks at
  double free_distance = 9.0;               // m from the look-at point
  double free_azimuth = -130.0;             // deg, about world z
  double free_elevation = -25.0;            // deg, negative looks down
  double chase_distance = 2.5;              // m behind the drone
  double chase_elevation = -20.0;           // deg
  std::string backend =
      "osmesa";  // osmesa (software, no GPU) | egl (GPU, libEGL opened at run time)
  std::string ffmpeg = "ffmpeg";  // program that encodes MP4: a path, or a name looked up in PATH
  int crf = 23;                   // x264 constant rate factor: 0 lossless .. 51 worst
  std::string x264_preset = "veryfast";  // x264 speed/size trade-off

  void Describe(ParamList& p);
  std::vector<ParamError> Validate() const;

  bool paper() const { return quality == "paper"; }
};

// Throws BadInputError naming every bad field ("render.width: ...") of `params`.
void CheckRenderParams(const RenderParams& params);

}  // namespace airpilot::render
