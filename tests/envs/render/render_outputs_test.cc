// Whole renders to real files: MP4s checked with ffprobe, PNG frames read back, and every bad
// input leaving nothing under the output names.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <stdexcept>

#include "common/errors.h"
#include "common/process.h"
#include "envs/render/frame_writers.h"
#include "envs/render/render_trajectory.h"
#include "tests/envs/render/render_test_support.h"

namespace airpilot::render {
namespace {

namespace fs = std::filesystem;
using testing::Line;
using testing::Listing;
using testing::TestDir;

// ffprobe's key=value lines of the first video stream, run through the same no-shell spawn.
std::map<std::string, std::string> Probe(const fs::path& video) {
  const ProcessResult r =
      RunProgram({"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                  "-show_entries", "stream=codec_name,pix_fmt,width,height,nb_read_frames,duration",
                  "-of", "default=noprint_wrappers=1", video.string()});
  EXPECT_TRUE(r.ok()) << r.Describe();
  std::map<std::string, std::string> fields;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const size_t eq = line.find('=');
    if (eq != std::string::npos) fields[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return fields;
}

class RenderOutputsTest : public airpilot::testing::MujocoTest {
 protected:
  RenderOutputsTest() : model_(testing::LoadTinyScene()), dir_(TestDir()) {
    params_ = testing::SmallParams();
    params_.width = 64;
    params_.height = 48;
    run_ = Line({-1, 0, 1}, {1, 0, 1.5}, 20);  // 0.04 .. 0.80 s
  }
  // The message of the exception `E` that rendering throws ("" if none or another).
  template <class E>
  std::string ErrorOf(const RenderOutputs& out, const std::vector<const Trajectory*>& runs = {}) {
    std::vector<const Trajectory*> r = runs.empty() ? std::vector<const Trajectory*>{&run_} : runs;
    try {
      RenderRuns(*model_, r, params_, out);
    } catch (const E& e) {
      return e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception type: " << e.what();
      return "";
    }
    ADD_FAILURE() << "no exception";
    return "";
  }

  testing::TestModel model_;
  fs::path dir_;
  RenderParams params_;
  Trajectory run_;
};

TEST_F(RenderOutputsTest, Mp4IsH264Yuv420pWithEveryFrameAndNothingElseIsLeft) {
  const fs::path video = dir_ / "flight.mp4";
  const RenderReport report =
      RenderRuns(*model_, std::vector<const Trajectory*>{&run_}, params_, {video.string(), ""});
  EXPECT_EQ(report.frames, 20);
  EXPECT_DOUBLE_EQ(report.video_seconds, 0.8);
  EXPECT_FALSE(report.gl_renderer.empty());
  auto probe = Probe(video);
  EXPECT_EQ(probe["codec_name"], "h264");
  EXPECT_EQ(probe["pix_fmt"], "yuv420p");
  EXPECT_EQ(probe["width"], "64");
  EXPECT_EQ(probe["height"], "48");
  EXPECT_EQ(probe["nb_read_frames"], "20");
  EXPECT_NEAR(std::stod(probe["duration"]), 0.8, 1e-6);
  EXPECT_EQ(Listing(dir_), std::vector<std::string>{"flight.mp4"});  // no temporary left
  EXPECT_EQ(fs::status(video).permissions() & fs::perms::others_read, fs::perms::others_read);

  // Upright: the red drone of the decoded first frame is where the renderer put it.
  const ProcessResult decoded =
      RunProgram({"ffmpeg", "-v", "error", "-i", video.string(), "-frames:v", "1", "-f", "rawvideo",
                  "-pix_fmt", "rgb24", "pipe:1"});
  ASSERT_TRUE(decoded.ok()) << decoded.Describe();
  testing::Frame from_video{64, 48, std::vector<uint8_t>(decoded.out.begin(), decoded.out.end())};
  ASSERT_EQ(from_video.rgb.size(), 64u * 48 * 3);
  TrajectoryRenderer r(*model_, {&run_}, params_);
  testing::Frame rendered{64, 48, std::vector<uint8_t>(r.frame_bytes())};
  r.Render(0, rendered.rgb.data());
  int n_video = 0, n_rendered = 0;
  const Eigen::Vector2d in_video = testing::Centroid(from_video, testing::IsRed, &n_video);
  const Eigen::Vector2d in_frame = testing::Centroid(rendered, testing::IsRed, &n_rendered);
  EXPECT_GT(n_video, 2);
  EXPECT_LT((in_video - in_frame).norm(), 1.5)
      << in_video.transpose() << " vs " << in_frame.transpose();
}

TEST_F(RenderOutputsTest, SideBySideMp4HoldsBothRunsForTheLongerOnesDuration) {
  const Trajectory shorter = Line({0, 0, 1}, {1, 0, 1}, 10);
  const fs::path video = dir_ / "compare.mp4";
  params_.fps = 50;
  RenderRuns(*model_, std::vector<const Trajectory*>{&shorter, &run_}, params_,
             {video.string(), ""});
  auto probe = Probe(video);
  EXPECT_EQ(probe["nb_read_frames"], "39");  // 0.04 .. 0.80 s at 50 frames/s
  EXPECT_EQ(probe["width"], "64");
}

TEST_F(RenderOutputsTest, PngFramesAreTheRenderedFrames) {
  params_.end_time = 0.12;  // 3 frames
  const fs::path frames = dir_ / "frames";
  const fs::path video = dir_ / "both.mp4";
  RenderRuns(*model_, std::vector<const Trajectory*>{&run_}, params_,
             {video.string(), frames.string()});
  EXPECT_EQ(Listing(frames),
            (std::vector<std::string>{"frame_000000.png", "frame_000001.png", "frame_000002.png"}));
  EXPECT_EQ(Probe(video)["nb_read_frames"], "3");
  // The frame as the renderer hands it over, written by the same PNG writer, is the same file.
  TrajectoryRenderer r(*model_, {&run_}, params_);
  std::vector<uint8_t> rgb(r.frame_bytes());
  r.Render(2, rgb.data());
  const fs::path again = dir_ / "again.png";
  WritePng(again.string(), rgb.data(), params_.width, params_.height);
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(frames / "frame_000002.png"), bytes(again));
}

TEST_F(RenderOutputsTest, AnUnknownCameraIsNamedWithTheChoices) {
  params_.camera = "nowhere";
  const std::string e = ErrorOf<airpilot::BadInputError>({(dir_ / "x.mp4").string(), ""});
  EXPECT_NE(e.find("unknown camera 'nowhere'; one of: chase, free, front"), std::string::npos) << e;
  EXPECT_TRUE(Listing(dir_).empty());
}

TEST_F(RenderOutputsTest, AFrameBeyondTheGlLimitIsRefusedBeforeMuJoCoSeesIt) {
  params_.width = 30000;
  params_.height = 16;
  const std::string e = ErrorOf<airpilot::BadInputError>({"", (dir_ / "frames").string()});
  EXPECT_NE(e.find("exceeds the OpenGL limit"), std::string::npos) << e;
  EXPECT_NE(e.find("osmesa"), std::string::npos) << e;
}

TEST_F(RenderOutputsTest, AnOutputDirectoryThatCannotBeWrittenIsNamed) {
  const fs::path blocker = dir_ / "a-file";
  std::ofstream(blocker) << "not a directory";
  std::string e = ErrorOf<airpilot::BadInputError>({(blocker / "out.mp4").string(), ""});
  EXPECT_NE(e.find("MP4 output: '" + blocker.string() + "' is not a directory"), std::string::npos)
      << e;
  e = ErrorOf<airpilot::BadInputError>({(blocker / "sub" / "out.mp4").string(), ""});
  EXPECT_NE(e.find("MP4 output: cannot create directory"), std::string::npos) << e;
  e = ErrorOf<airpilot::BadInputError>({"", (blocker / "frames").string()});
  EXPECT_NE(e.find("PNG frames"), std::string::npos) << e;
  e = ErrorOf<airpilot::BadInputError>({dir_.string(), ""});
  EXPECT_NE(e.find("is a directory"), std::string::npos) << e;
  EXPECT_EQ(Listing(dir_), std::vector<std::string>{"a-file"});
}

TEST_F(RenderOutputsTest, AMissingFfmpegIsBadInputAndLeavesNoFile) {
  params_.ffmpeg = (dir_ / "no-such-ffmpeg").string();
  const std::string e = ErrorOf<airpilot::BadInputError>({(dir_ / "x.mp4").string(), ""});
  EXPECT_NE(e.find("render.ffmpeg: cannot run '" + params_.ffmpeg + "'"), std::string::npos) << e;
  EXPECT_TRUE(Listing(dir_).empty());
}

TEST_F(RenderOutputsTest, AFailingFfmpegLeavesNoPartialMp4AndNoFrames) {
  for (const char* program : {"false", "true"}) {  // exits 1; exits 0 having encoded nothing
    params_.ffmpeg = program;
    const std::string e =
        ErrorOf<std::runtime_error>({(dir_ / "x.mp4").string(), (dir_ / "frames").string()});
    EXPECT_NE(e.find("ffmpeg (" + std::string(program) + ")"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(dir_ / "x.mp4"));
    EXPECT_TRUE(Listing(dir_ / "frames").empty()) << program;
    EXPECT_EQ(Listing(dir_), std::vector<std::string>{"frames"}) << program;  // no temporary
  }
}

TEST_F(RenderOutputsTest, FfmpegsOwnErrorIsReported) {
  // The params only admit presets x264 knows, so the writer is driven directly with one it
  // refuses: the real ffmpeg fails, and its stderr is in the message.
  Mp4Settings s;
  s.width = 64;
  s.height = 48;
  s.preset = "no-such-preset";
  const fs::path video = dir_ / "bad.mp4";
  std::vector<uint8_t> frame(64 * 48 * 3, 128);
  std::string message;
  try {
    SigpipeBlocker no_sigpipe;
    Mp4Writer writer(video.string(), s);
    for (int i = 0; i < 50; ++i) writer.Write(frame.data());
    writer.Finish();
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("ffmpeg (ffmpeg) exit status"), std::string::npos) << message;
  EXPECT_NE(message.find("no-such-preset"), std::string::npos) << message;  // from its stderr
  EXPECT_TRUE(Listing(dir_).empty());
}

TEST_F(RenderOutputsTest, EmptyOrBrokenTrajectoriesAreNamed) {
  Trajectory empty;
  empty.controller = "airpilot";
  std::string e = ErrorOf<airpilot::BadInputError>({(dir_ / "x.mp4").string(), ""}, {&empty});
  EXPECT_NE(e.find("controller 'airpilot'): the trajectory has no samples"), std::string::npos)
      << e;
  e = ErrorOf<airpilot::BadInputError>({(dir_ / "x.mp4").string(), ""}, {&run_, &empty});
  EXPECT_NE(e.find("right trajectory"), std::string::npos) << e;
  EXPECT_TRUE(Listing(dir_).empty());
}

TEST_F(RenderOutputsTest, OddSizesForMp4NoOutputAndAModelWithoutTheDroneJointAreRefused) {
  params_.width = 65;
  std::string e = ErrorOf<airpilot::BadInputError>({(dir_ / "x.mp4").string(), ""});
  EXPECT_NE(e.find("must be even"), std::string::npos) << e;
  params_.width = 64;
  e = ErrorOf<airpilot::BadInputError>({"", ""});
  EXPECT_NE(e.find("no output"), std::string::npos) << e;
  char error[1000] = "";
  testing::TestModel bare(
      mj_loadXML(airpilot::testing::WriteTemp("bare.xml",
                                              "<mujoco><worldbody><geom size='1'/></worldbody>"
                                              "</mujoco>")
                     .c_str(),
                 nullptr, error, sizeof(error)));
  ASSERT_TRUE(bare) << error;
  try {
    RenderRuns(*bare, std::vector<const Trajectory*>{&run_}, params_, {"", dir_.string()});
    ADD_FAILURE() << "no exception";
  } catch (const airpilot::BadInputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("free joint 'root'"), std::string::npos) << ex.what();
  }
  EXPECT_TRUE(Listing(dir_).empty());
}

}  // namespace
}  // namespace airpilot::render
