#include "envs/render/render_trajectory.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/errors.h"
#include "envs/render/frame_queue.h"
#include "envs/render/frame_writers.h"

namespace airpilot::render {
namespace {

// Frames in flight between the render thread and the writer: enough to cover the jitter of a
// pipe write or a PNG compression, few enough that memory does not grow (3 x 2.8 MB at 720p).
constexpr int kQueueDepth = 3;

}  // namespace

FramePlan PlanFrames(std::span<const TrajectoryReplay> runs, const RenderParams& params) {
  double first = runs[0].first_time(), last = runs[0].last_time();
  for (const TrajectoryReplay& r : runs) {
    first = std::min(first, r.first_time());
    last = std::max(last, r.last_time());
  }
  FramePlan plan;
  plan.fps = params.fps;
  plan.first_time_s = std::max(first, params.start_time);
  const double end = params.end_time < 0 ? last : std::min(last, params.end_time);
  if (plan.first_time_s > end) {
    throw BadInputError("render.start_time " + std::to_string(params.start_time) +
                        " s: no frame before the end at " + std::to_string(end) + " s");
  }
  // The epsilon keeps a frame that lands on the end up to rounding (0.96 s * 25 = 23.999...).
  plan.count = static_cast<int>(std::floor((end - plan.first_time_s) * plan.fps + 1e-6)) + 1;
  return plan;
}

Mp4Settings Mp4SettingsOf(const RenderParams& params) {
  Mp4Settings s;
  s.width = params.width;
  s.height = params.height;
  s.fps = params.fps;
  s.crf = params.crf;
  s.preset = params.x264_preset;
  s.ffmpeg = params.ffmpeg;
  return s;
}

TrajectoryRenderer::TrajectoryRenderer(const mjModel& model, std::vector<const Trajectory*> runs,
                                       const RenderParams& params)
    : params_(params), runs_(std::move(runs)) {
  CheckRenderParams(params_);
  if (runs_.empty() || runs_.size() > 2) {
    throw BadInputError("render one trajectory, or two side by side");
  }
  std::vector<double> azimuth;
  for (size_t i = 0; i < runs_.size(); ++i) {
    if (runs_[i] == nullptr) throw std::logic_error("null trajectory");
    CheckTrajectory(*runs_[i], runs_.size() == 1 ? "trajectory"
                               : i == 0          ? "left trajectory"
                                                 : "right trajectory");
    replays_.emplace_back(*runs_[i], params_.interpolation == "linear");
    azimuth.push_back(replays_.back().TravelAzimuth(model.vis.global.azimuth));
  }
  plan_ = PlanFrames(replays_, params_);
  scene_ = std::make_unique<SceneRenderer>(model, params_, static_cast<int>(runs_.size()), azimuth);
}

void TrajectoryRenderer::Render(int k, uint8_t* rgb, bool bottom_up) {
  const double t = plan_.time(k);
  for (int v = 0; v < static_cast<int>(replays_.size()); ++v) {
    TrajectoryReplay& r = replays_[v];
    r.Seek(t);
    ViewContent content;
    content.position = r.state().position;
    content.attitude = r.state().attitude;
    if (params_.trail) content.trail = r.trail();
    if (params_.planned_path) content.planned = r.planned();
    content.target = &r.state().target;
    if (params_.overlay) {
      content.overlay_titles = r.overlay_titles();
      content.overlay_values = r.overlay_values();
    }
    scene_->RenderView(v, content);
  }
  scene_->ReadFrame(rgb, bottom_up);
}

RenderReport RenderRuns(const mjModel& model, std::span<const Trajectory* const> runs,
                        const RenderParams& params, const RenderOutputs& outputs) {
  const auto start = std::chrono::steady_clock::now();
  if (outputs.mp4_path.empty() && outputs.png_dir.empty()) {
    throw BadInputError("render: no output (give an MP4 path, a PNG directory or both)");
  }
  // Bad input that needs no GL is caught before the context is made or ffmpeg is started.
  TrajectoryRenderer renderer(model, {runs.begin(), runs.end()}, params);

  std::vector<std::unique_ptr<FrameSink>> sinks;
  if (!outputs.png_dir.empty()) {
    sinks.push_back(std::make_unique<PngFrameWriter>(outputs.png_dir, params.width, params.height));
  }
  if (!outputs.mp4_path.empty()) {
    sinks.push_back(std::make_unique<Mp4Writer>(outputs.mp4_path, Mp4SettingsOf(params)));
  }
  FrameQueue queue(renderer.frame_bytes(), kQueueDepth, std::move(sinks));
  for (int k = 0; k < renderer.frame_count(); ++k) {
    renderer.Render(k, queue.Acquire(), /*bottom_up=*/true);
    queue.Submit();
  }
  queue.Finish();

  RenderReport report;
  report.frames = renderer.frame_count();
  report.first_time_s = renderer.plan().time(0);
  report.last_time_s = renderer.plan().time(report.frames - 1);
  report.video_seconds = report.frames / params.fps;
  report.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.frames_per_second = report.frames / std::max(report.wall_seconds, 1e-9);
  report.gl_renderer = renderer.scene().gl().renderer();
  return report;
}

RenderReport RenderTrajectory(const QuadrotorModel& model, const Trajectory& run,
                              const RenderParams& params, const RenderOutputs& outputs) {
  const Trajectory* runs[] = {&run};
  return RenderRuns(*model.model(), runs, params, outputs);
}

RenderReport RenderSideBySide(const QuadrotorModel& model, const Trajectory& left,
                              const Trajectory& right, const RenderParams& params,
                              const RenderOutputs& outputs) {
  const Trajectory* runs[] = {&left, &right};
  return RenderRuns(*model.model(), runs, params, outputs);
}

}  // namespace airpilot::render
