// Render benchmark: in one process, bare MuJoCo rendering (mjv_updateScene + mjr_render +
// mjr_readPixels, nothing else) against our pipeline (replay, decorations, overlay, flipped
// read-back, frame queue), each without and with libx264 encoding through ffmpeg, for the fast
// and paper settings; frames/s per variant as the median of several interleaved repetitions, and
// the ratios the issue asks for (ours >= 0.9x bare at the same settings, fast + x264 >= 25/s).
//
// Usage: render_bench [--model FILE] [--width W] [--height H] [--frames N] [--reps R]
//                     [--camera NAME] [--quality fast,paper] [--presets veryfast,faster,...]
//                     [--ffmpeg PATH] [--ablate]
// --ablate adds rows of our pipeline without the overlay and without the trail (what each costs).
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/errors.h"
#include "common/process.h"
#include "envs/quadrotor_model.h"
#include "envs/render/frame_queue.h"
#include "envs/render/frame_writers.h"
#include "envs/render/gl_context.h"
#include "envs/render/render_trajectory.h"
#include "experiments/config/airframe_loader.h"

namespace airpilot::render {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  // The shipped scene, found from this file's own path (CMake compiles it by absolute path).
  std::string model = (std::filesystem::path(__FILE__).parent_path().parent_path() /
                       "models/airframes/clover4/scene.xml")
                          .string();
  int width = 1280, height = 720, frames = 120, reps = 5;
  std::string camera = "overview";
  std::vector<std::string> qualities = {"fast", "paper"};
  std::vector<std::string> presets = {"veryfast"};
  std::string ffmpeg = "ffmpeg";
  bool ablate = false;
};

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string p; std::getline(in, p, ',');) {
    if (!p.empty()) parts.push_back(p);
  }
  return parts;
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw BadInputError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--model")
      o.model = value();
    else if (a == "--width")
      o.width = std::stoi(value());
    else if (a == "--height")
      o.height = std::stoi(value());
    else if (a == "--frames")
      o.frames = std::stoi(value());
    else if (a == "--reps")
      o.reps = std::stoi(value());
    else if (a == "--camera")
      o.camera = value();
    else if (a == "--quality")
      o.qualities = Split(value());
    else if (a == "--presets")
      o.presets = Split(value());
    else if (a == "--ffmpeg")
      o.ffmpeg = value();
    else if (a == "--ablate")
      o.ablate = true;
    else
      throw BadInputError("unknown option " + a + " (see the comment atop render_bench.cc)");
  }
  if (o.frames < 2 || o.reps < 1 || o.presets.empty()) throw BadInputError("bad counts");
  return o;
}

// A flight from the paper's start to its target with an overshoot, one sample per agent step:
// what our pipeline replays (the trail grows, the overlay changes every frame).
Trajectory Flight(int samples) {
  Trajectory t;
  t.controller = "px4-default";
  const Eigen::Vector3d start(0, 0, 1), target(5, 5, 1.5);
  for (int i = 0; i < samples; ++i) {
    const double a = static_cast<double>(i) / (samples - 1);
    const double s = 1.0 - std::exp(-5 * a) * std::cos(6 * a);  // approach with an overshoot
    TrajectorySample x;
    x.time_s = (i + 1) * 0.04;
    x.position = start + s * (target - start);
    x.velocity = (target - start) * 0.5;
    x.attitude =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * std::sin(8 * a), Eigen::Vector3d::UnitX()));
    x.target = target;
    x.gains = Eigen::Vector3d(1.0, 0.05, 0.2);
    t.samples.push_back(x);
  }
  return t;
}

RenderParams Params(const Options& o, const std::string& quality, const std::string& preset) {
  RenderParams p;
  p.width = o.width;
  p.height = o.height;
  p.camera = o.camera;
  p.quality = quality;
  p.x264_preset = preset;
  p.ffmpeg = o.ffmpeg;
  return p;
}

// Bare MuJoCo at the same settings: its own context, model copy and scene, the three calls per
// frame; with `encode`, each frame written as it comes (bottom-up, unflipped) to the same ffmpeg
// command line from the render thread, as the simplest pipeline would.
class Bare {
 public:
  Bare(const mjModel& model, const RenderParams& p) : p_(p) {
    gl_ = GlContext::Create(p.backend);
    m_ = mj_copyModel(nullptr, &model);
    m_->vis.global.offwidth = p.width;
    m_->vis.global.offheight = p.height;
    m_->vis.quality.offsamples = p.paper() ? std::min(4, gl_->limits().max_samples) : 0;
    d_ = mj_makeData(m_);
    mj_kinematics(m_, d_);
    mj_camlight(m_, d_);
    mjv_defaultOption(&opt_);
    mjv_defaultScene(&scn_);
    mjv_makeScene(m_, &scn_, 1000);
    scn_.flags[mjRND_SHADOW] = p.paper();
    scn_.flags[mjRND_REFLECTION] = p.paper();
    mjv_defaultFreeCamera(m_, &cam_);
    const int id = mj_name2id(m_, mjOBJ_CAMERA, p.camera.c_str());
    if (id >= 0) {
      cam_.type = mjCAMERA_FIXED;
      cam_.fixedcamid = id;
    }
    mjr_defaultContext(&con_);
    mjr_makeContext(m_, &con_, mjFONTSCALE_150);
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    rgb_.resize(static_cast<size_t>(p.width) * p.height * 3);
  }
  ~Bare() {
    gl_->MakeCurrent();
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  // Seconds for `frames` frames (with encoding: from starting ffmpeg to its exit).
  double Run(int frames, bool encode, const fs::path& out) {
    gl_->MakeCurrent();
    const mjrRect rect = {0, 0, p_.width, p_.height};
    const auto start = Clock::now();
    std::unique_ptr<Subprocess> ffmpeg;
    if (encode) {
      ffmpeg = std::make_unique<Subprocess>(FfmpegArguments(Mp4SettingsOf(p_), out.string()), true,
                                            false);
    }
    for (int k = 0; k < frames; ++k) {
      mjv_updateScene(m_, d_, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
      mjr_render(rect, &scn_, &con_);
      mjr_readPixels(rgb_.data(), nullptr, rect, &con_);
      if (ffmpeg && !ffmpeg->Write(rgb_.data(), rgb_.size())) break;
    }
    if (ffmpeg) {
      const ProcessResult r = ffmpeg->Wait();
      if (!r.ok()) throw std::runtime_error("bare ffmpeg: " + r.Describe());
    }
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

 private:
  RenderParams p_;
  std::unique_ptr<GlContext> gl_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  mjvOption opt_;
  mjvScene scn_;
  mjvCamera cam_;
  mjrContext con_;
  std::vector<uint8_t> rgb_;
};

// Our pipeline, set up once (context, scene): per run the frames through the FrameQueue, with
// an Mp4Writer as its sink when encoding (timed from starting ffmpeg to the renamed file).
double Ours(TrajectoryRenderer& r, bool encode, const fs::path& out) {
  const int frames = r.frame_count();
  const auto start = Clock::now();
  std::vector<std::unique_ptr<FrameSink>> sinks;
  if (encode) sinks.push_back(std::make_unique<Mp4Writer>(out.string(), Mp4SettingsOf(r.params())));
  FrameQueue queue(r.frame_bytes(), 3, std::move(sinks));
  for (int k = 0; k < frames; ++k) {
    r.Render(k, queue.Acquire(), /*bottom_up=*/true);
    queue.Submit();
  }
  queue.Finish();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int Main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  // The scene with the Clover's airframe (the folder beside the shipped scene's).
  const QuadrotorModel clover(
      o.model, LoadAirframe((std::filesystem::path(__FILE__).parent_path().parent_path() /
                             "models/airframes/clover4")
                                .string()));
  const mjModel& model = *clover.model();
  const Trajectory flight = Flight(o.frames);
  const fs::path dir =
      fs::temp_directory_path() / ("airpilot_render_bench_" + std::to_string(getpid()));
  fs::create_directories(dir);

  std::printf(
      "render_bench: %dx%d, %d frames per run, %d interleaved repetitions, camera %s, "
      "%u hardware threads\n",
      o.width, o.height, o.frames, o.reps, o.camera.c_str(), std::thread::hardware_concurrency());
  std::map<std::string, double> median;  // frames/s
  std::vector<std::string> order;
  for (const std::string& quality : o.qualities) {
    const RenderParams base = Params(o, quality, o.presets[0]);
    Bare bare(model, base);
    std::vector<std::unique_ptr<TrajectoryRenderer>> ours;
    for (const std::string& preset : o.presets) {
      ours.push_back(std::make_unique<TrajectoryRenderer>(
          model, std::vector<const Trajectory*>{&flight}, Params(o, quality, preset)));
    }
    std::unique_ptr<TrajectoryRenderer> no_overlay, no_trail;
    if (o.ablate) {
      RenderParams p = Params(o, quality, o.presets[0]);
      p.overlay = false;
      no_overlay =
          std::make_unique<TrajectoryRenderer>(model, std::vector<const Trajectory*>{&flight}, p);
      p.overlay = true;
      p.trail = false;
      no_trail =
          std::make_unique<TrajectoryRenderer>(model, std::vector<const Trajectory*>{&flight}, p);
    }
    if (quality == o.qualities.front()) {
      std::printf("GL renderer: %s\n\n", ours[0]->scene().gl().renderer().c_str());
    }
    // Warm-up, not recorded: the first frames of a context compile shaders and upload textures.
    bare.Run(2, false, {});
    for (auto& r : ours) Ours(*r, false, {});
    std::map<std::string, std::vector<double>> fps;
    auto record = [&](const std::string& name, double seconds) {
      if (fps.find(name) == fps.end()) order.push_back(name);
      fps[name].push_back(o.frames / seconds);
    };
    const std::string q = quality + " ";
    for (int rep = 0; rep < o.reps; ++rep) {
      record("bare " + q, bare.Run(o.frames, false, {}));
      record("ours " + q, Ours(*ours[0], false, {}));
      record("bare " + q + "+ x264 " + o.presets[0], bare.Run(o.frames, true, dir / "bare.mp4"));
      for (size_t i = 0; i < o.presets.size(); ++i) {
        record("ours " + q + "+ x264 " + o.presets[i], Ours(*ours[i], true, dir / "ours.mp4"));
      }
      if (o.ablate) {
        record("ours " + q + "no overlay", Ours(*no_overlay, false, {}));
        record("ours " + q + "no trail", Ours(*no_trail, false, {}));
      }
    }
    for (auto& [name, values] : fps) median[name] = Median(values);
  }
  fs::remove_all(dir);

  std::printf("%-34s %10s   %s\n", "variant", "frames/s", "ratio");
  for (const std::string& name : order) {
    std::string ratio;
    if (name.rfind("ours ", 0) == 0) {
      // Against bare at the same quality, with x264 against bare + x264 (the first preset).
      std::string quality = name.substr(5, name.find(' ', 5) - 5);
      const bool x264 = name.find("x264") != std::string::npos;
      const std::string ref = "bare " + quality + " " + (x264 ? "+ x264 " + o.presets[0] : "");
      std::string shown = ref;
      while (!shown.empty() && shown.back() == ' ') shown.pop_back();
      char text[64];
      std::snprintf(text, sizeof(text), "%.2fx %s", median[name] / median[ref], shown.c_str());
      ratio = text;
    }
    std::printf("%-34s %10.1f   %s\n", name.c_str(), median[name], ratio.c_str());
  }
  const std::string realtime = "ours fast + x264 " + o.presets[0];
  if (median.count(realtime)) {
    std::printf("\nreal time (>= 25 frames/s) with the fast preset and x264: %s (%.1f)\n",
                median[realtime] >= 25.0 ? "yes" : "no", median[realtime]);
  }
  return 0;
}

}  // namespace
}  // namespace airpilot::render

int main(int argc, char** argv) {
  try {
    return airpilot::render::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_bench: %s\n", e.what());
    return 2;
  }
}
