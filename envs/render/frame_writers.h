// Frame writers: RGB24 frames as OpenGL reads them (bottom row first), in order -> PNG files
// (libpng) or an MP4 (H.264, yuv420p) encoded by an ffmpeg child fed through a pipe. Each writes
// under temporary names beside its output and renames at Finish(); destroyed unfinished, it removes
// them.
#pragma once

#include <sys/uio.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/process.h"

namespace airpilot::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // width * height * 3 bytes, bottom row first: the sinks flip while writing rows out, so no pass
  // over the frame is spent on it.
  virtual void Write(const uint8_t* rgb) = 0;
  // Completes the output under its final name; throws std::runtime_error when that fails.
  virtual void Finish() = 0;
  // Called from another thread while Write may be blocked: make it return soon (the sink is
  // destroyed unfinished afterwards).
  virtual void Abort() {}
};

// Writes one PNG (8-bit RGB) to `path` from rows top first, or bottom first with `bottom_up`;
// throws std::runtime_error on failure.
void WritePng(const std::string& path, const uint8_t* rgb, int width, int height,
              bool bottom_up = false);

// The directory `dir`, created when missing; throws BadInputError when it cannot be
// created or written.
void PrepareOutputDirectory(const std::string& dir, const std::string& what);

// dir/frame_000000.png, frame_000001.png, ...: each frame is written to a temporary name and
// renamed when complete, so a frame file is never half written; unfinished, removes the frames
// it wrote.
class PngFrameWriter : public FrameSink {
 public:
  PngFrameWriter(const std::string& dir, int width, int height);
  ~PngFrameWriter() override;
  void Write(const uint8_t* rgb) override;
  void Finish() override { finished_ = true; }
  static std::string FrameName(int index);  // "frame_000042.png"

 private:
  std::string dir_;
  int width_, height_;
  int count_ = 0;
  bool finished_ = false;
};

struct Mp4Settings {
  int width = 0, height = 0;  // px, both even (yuv420p halves the chroma planes)
  double fps = 25.0;
  int crf = 23;
  std::string preset = "veryfast";
  std::string ffmpeg = "ffmpeg";
};

// The ffmpeg command line that encodes raw RGB24 frames from stdin to `output` (MP4, H.264,
// yuv420p, moov atom first so that browsers start playing before the download ends).
std::vector<std::string> FfmpegArguments(const Mp4Settings& settings, const std::string& output);

// Writes frames to an ffmpeg child encoding to a temporary file beside `path` (".NAME.tmp.<host>.
// <pid>", one a kill left removed first); Finish() waits for ffmpeg, checks its exit status and
// renames the file to `path` (through a symlink: to its file, the link kept). Throws
// BadInputError for odd sizes, an output directory that cannot be written or an ffmpeg that
// cannot be run, std::runtime_error when ffmpeg fails (with its stderr).
class Mp4Writer : public FrameSink {
 public:
  Mp4Writer(const std::string& path, const Mp4Settings& settings);
  ~Mp4Writer() override;
  void Write(const uint8_t* rgb) override;
  void Finish() override;
  void Abort() override { ffmpeg_->Signal(); }
  const std::string& temporary_path() const { return temp_; }

 private:
  [[noreturn]] void Fail(const std::string& what);

  std::string path_, temp_;
  std::string target_;  // path_, or the file its symlink leads to
  int width_, height_;
  std::vector<iovec> rows_;  // reused: the rows of a frame, top first, for one writev
  std::unique_ptr<Subprocess> ffmpeg_;
  bool finished_ = false;
};

}  // namespace airpilot::render
