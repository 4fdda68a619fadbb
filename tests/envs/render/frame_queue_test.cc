#include "envs/render/frame_queue.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <set>
#include <stdexcept>

#include "envs/render/frame_writers.h"
#include "tests/envs/render/render_test_support.h"

namespace airpilot::render {
namespace {

using testing::Listing;
using testing::TestDir;

// Records what it is handed: the first byte of each frame and the buffer it came in.
class RecordingSink : public FrameSink {
 public:
  RecordingSink(std::vector<int>* firsts, std::set<const uint8_t*>* buffers, int fail_at = -1,
                bool* finished = nullptr)
      : firsts_(firsts), buffers_(buffers), fail_at_(fail_at), finished_(finished) {}
  void Write(const uint8_t* rgb) override {
    if (static_cast<int>(firsts_->size()) == fail_at_) throw std::runtime_error("disk full");
    firsts_->push_back(rgb[0]);
    buffers_->insert(rgb);
  }
  void Finish() override {
    if (finished_ != nullptr) *finished_ = true;
  }

 private:
  std::vector<int>* firsts_;
  std::set<const uint8_t*>* buffers_;
  int fail_at_;
  bool* finished_;
};

TEST(FrameQueueTest, WritesEveryFrameInOrderThroughAFixedSetOfBuffers) {
  std::vector<int> firsts;
  std::set<const uint8_t*> buffers;
  bool finished = false;
  std::vector<std::unique_ptr<FrameSink>> sinks;
  sinks.push_back(std::make_unique<RecordingSink>(&firsts, &buffers, -1, &finished));
  FrameQueue queue(64, 3, std::move(sinks));
  for (int k = 0; k < 200; ++k) {
    uint8_t* frame = queue.Acquire();
    frame[0] = static_cast<uint8_t>(k);
    queue.Submit();
  }
  queue.Finish();
  ASSERT_EQ(firsts.size(), 200u);
  for (int k = 0; k < 200; ++k) EXPECT_EQ(firsts[k], k % 256);
  EXPECT_LE(buffers.size(), 3u);  // memory does not grow with the number of frames
  EXPECT_TRUE(finished);
  EXPECT_EQ(queue.written(), 200);
}

TEST(FrameQueueTest, AWriterErrorReachesTheRenderThreadAndNothingIsFinished) {
  std::vector<int> firsts;
  std::set<const uint8_t*> buffers;
  bool finished = false;
  std::vector<std::unique_ptr<FrameSink>> sinks;
  sinks.push_back(std::make_unique<RecordingSink>(&firsts, &buffers, 5, &finished));
  FrameQueue queue(16, 2, std::move(sinks));
  EXPECT_THROW(
      {
        for (int k = 0; k < 100; ++k) {
          queue.Acquire();
          queue.Submit();
        }
        queue.Finish();
      },
      std::runtime_error);
  EXPECT_FALSE(finished);
  EXPECT_EQ(firsts.size(), 5u);
}

// Reads an 8-bit RGB PNG back.
std::vector<uint8_t> ReadPng(const std::string& path, int* width, int* height) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return {};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<uint8_t> rgb;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return {};
  }
  png_init_io(png, f);
  png_read_info(png, info);
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  EXPECT_EQ(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
  EXPECT_EQ(png_get_bit_depth(png, info), 8);
  rgb.resize(static_cast<size_t>(*width) * *height * 3);
  for (int y = 0; y < *height; ++y) png_read_row(png, rgb.data() + y * *width * 3, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return rgb;
}

TEST(PngFrameWriterTest, WritesNumberedFramesThatReadBackExactlyTopRowFirst) {
  const auto dir = TestDir() / "frames";  // created by the writer
  std::vector<uint8_t> frame(5 * 3 * 3);
  for (size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<uint8_t>(i * 7);
  {
    PngFrameWriter writer(dir.string(), 5, 3);
    writer.Write(frame.data());
    writer.Write(frame.data());
    writer.Finish();
  }
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"frame_000000.png", "frame_000001.png"}));
  int w = 0, h = 0;
  // The writer takes rows as OpenGL gives them, bottom first; the file holds them top first.
  std::vector<uint8_t> top_first(frame.size());
  for (int y = 0; y < 3; ++y) {
    std::copy_n(frame.begin() + (2 - y) * 15, 15, top_first.begin() + y * 15);
  }
  EXPECT_EQ(ReadPng((dir / "frame_000001.png").string(), &w, &h), top_first);
  EXPECT_EQ(w, 5);
  EXPECT_EQ(h, 3);
}

TEST(PngFrameWriterTest, UnfinishedRemovesTheFramesItWrote) {
  const auto dir = TestDir();
  std::vector<uint8_t> frame(4 * 4 * 3, 100);
  {
    PngFrameWriter writer(dir.string(), 4, 4);
    writer.Write(frame.data());
  }
  EXPECT_TRUE(Listing(dir).empty());
}

}  // namespace
}  // namespace airpilot::render
