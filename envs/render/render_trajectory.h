// Trajectory rendering: a loaded model + one stored Trajectory (or two, side by side) +
// RenderParams -> frames at params.fps posed from the recorded states (never re-simulated) ->
// streamed to PNG frames and/or an MP4. The entry point `airpilot render` calls.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/errors.h"
#include "envs/quadrotor_model.h"
#include "envs/render/frame_writers.h"
#include "envs/render/render_params.h"
#include "envs/render/scene_renderer.h"
#include "envs/render/trajectory_replay.h"
#include "envs/trajectory.h"

namespace airpilot::render {

struct RenderOutputs {
  std::string mp4_path;  // "" : no video; else written via a temporary beside it, then renamed
  std::string png_dir;   // "" : no frames; else dir/frame_000000.png ... (created when missing)
};

struct RenderReport {
  int frames = 0;
  double first_time_s = 0.0, last_time_s = 0.0;  // trajectory time of the first and last frame
  double video_seconds = 0.0;                    // frames / fps
  double wall_seconds = 0.0;                     // rendering and writing, all of it
  double frames_per_second = 0.0;                // frames / wall_seconds
  std::string gl_renderer;                       // GL_RENDERER of the context, e.g. llvmpipe
};

// The frame times of runs: k / fps after the first frame, which is at start_time or the first
// sample (the later); the last frame at or before end_time or the last sample (the earlier).
struct FramePlan {
  double first_time_s = 0.0;
  double fps = 25.0;
  int count = 0;
  double time(int k) const { return first_time_s + k / fps; }
};
// Throws BadInputError when the window holds no frame.
FramePlan PlanFrames(std::span<const TrajectoryReplay> runs, const RenderParams& params);

// The encoder settings of params (size, rate, crf, preset, program).
Mp4Settings Mp4SettingsOf(const RenderParams& params);

// Frames of one run, or two side by side (left: runs[0]), posed from the recordings. Owns the GL
// context: create, render and destroy it on one thread.
class TrajectoryRenderer {
 public:
  // Checks params, runs and camera; throws BadInputError for bad input (naming it) and
  // std::runtime_error when no GL context can be made. `model` and `runs` must outlive this.
  TrajectoryRenderer(const mjModel& model, std::vector<const Trajectory*> runs,
                     const RenderParams& params);

  const FramePlan& plan() const { return plan_; }
  int frame_count() const { return plan_.count; }
  size_t frame_bytes() const { return static_cast<size_t>(params_.width) * params_.height * 3; }
  // Renders frame k (every view at plan().time(k)) into rgb: width * height * 3, top row first;
  // or bottom row first, as OpenGL reads it and the FrameSinks take it, with `bottom_up`.
  void Render(int k, uint8_t* rgb, bool bottom_up = false);

  const SceneRenderer& scene() const { return *scene_; }
  const TrajectoryReplay& replay(int view) const { return replays_[view]; }
  const RenderParams& params() const { return params_; }

 private:
  RenderParams params_;
  std::vector<const Trajectory*> runs_;
  std::vector<TrajectoryReplay> replays_;
  FramePlan plan_;
  std::unique_ptr<SceneRenderer> scene_;
};

// Renders every frame of `runs` (1 or 2) to `outputs`, streaming: a few frame buffers in flight,
// memory flat in the length of the video. Bad input throws BadInputError (the camera, a
// frame beyond the GL limit, an output directory that cannot be written, an ffmpeg that cannot be
// run, an empty or broken trajectory, no output at all); failures of the environment throw
// std::runtime_error (no GL context, ffmpeg failing). Whatever fails, nothing is left under
// outputs.mp4_path, and no frame under outputs.png_dir that this call wrote.
RenderReport RenderRuns(const mjModel& model, std::span<const Trajectory* const> runs,
                        const RenderParams& params, const RenderOutputs& outputs);
RenderReport RenderTrajectory(const QuadrotorModel& model, const Trajectory& run,
                              const RenderParams& params, const RenderOutputs& outputs);
// Two runs in one video: the frame split in two viewports, each with its drone, trail and overlay.
RenderReport RenderSideBySide(const QuadrotorModel& model, const Trajectory& left,
                              const Trajectory& right, const RenderParams& params,
                              const RenderOutputs& outputs);

}  // namespace airpilot::render
