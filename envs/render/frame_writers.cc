#include "envs/render/frame_writers.h"

#include <fcntl.h>
#include <png.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace airpilot::render {
namespace fs = std::filesystem;
namespace {

// libpng reports errors by longjmp; a FILE* must be closed on every path.
struct FileCloser {
  void operator()(FILE* f) const {
    if (f != nullptr) std::fclose(f);
  }
};

// ".name" + suffix: temporaries beside the output, hidden from a directory listing.
std::string HiddenName(const std::string& name, const char* suffix) {
  std::string hidden = ".";
  hidden.append(name).append(suffix);
  return hidden;
}

// The video's bytes on disk before its name is: a crash after the rename cannot leave it empty.
void SyncToDisk(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot sync " + path + " to disk: " + std::strerror(error));
  }
  ::close(fd);
}

std::string FormatFps(double fps) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", fps);
  return text;
}

}  // namespace

void WritePng(const std::string& path, const uint8_t* rgb, int width, int height, bool bottom_up) {
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("libpng: out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng failed to write " + path);
  }
  png_init_io(png, file.get());
  // Speed over size: frames are working material, and zlib's level 1 is much faster than 6.
  png_set_compression_level(png, 1);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    const int row = bottom_up ? height - 1 - y : y;
    png_write_row(png, rgb + static_cast<size_t>(row) * width * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0 || std::ferror(file.get())) {
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
}

void PrepareOutputDirectory(const std::string& dir, const std::string& what) {
  const fs::path p = dir.empty() ? fs::path(".") : fs::path(dir);
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    fs::create_directories(p, ec);
    if (ec) {
      throw BadInputError(what + ": cannot create directory '" + p.string() + "': " + ec.message());
    }
  }
  if (!fs::is_directory(p, ec)) {
    throw BadInputError(what + ": '" + p.string() + "' is not a directory");
  }
  if (access(p.c_str(), W_OK | X_OK) != 0) {
    throw BadInputError(what + ": cannot write to directory '" + p.string() +
                        "': " + std::strerror(errno));
  }
}

PngFrameWriter::PngFrameWriter(const std::string& dir, int width, int height)
    : dir_(dir), width_(width), height_(height) {
  PrepareOutputDirectory(dir, "PNG frames");
  // The hidden temporaries of frames a killed writer (of any earlier run) left here.
  RemoveDeadTemps(dir.empty() ? "." : dir,
                  [](std::string_view stem) { return stem.rfind(".frame_", 0) == 0; });
}

PngFrameWriter::~PngFrameWriter() {
  if (finished_) return;
  std::error_code ec;
  for (int i = 0; i < count_; ++i) fs::remove(fs::path(dir_) / FrameName(i), ec);
}

std::string PngFrameWriter::FrameName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%06d.png", index);
  return name;
}

void PngFrameWriter::Write(const uint8_t* rgb) {
  const fs::path final_path = fs::path(dir_) / FrameName(count_);
  const fs::path temp = fs::path(dir_) / TempName(HiddenName(FrameName(count_), ""));
  try {
    WritePng(temp.string(), rgb, width_, height_, /*bottom_up=*/true);
  } catch (...) {
    std::error_code ec;
    fs::remove(temp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(temp, final_path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw std::runtime_error("cannot rename " + temp.string() + ": " + ec.message());
  }
  ++count_;
}

std::vector<std::string> FfmpegArguments(const Mp4Settings& s, const std::string& output) {
  return {s.ffmpeg,
          "-hide_banner",
          "-nostdin",
          "-loglevel",
          "error",
          "-y",
          "-f",
          "rawvideo",
          "-pix_fmt",
          "rgb24",
          "-s",
          std::to_string(s.width) + "x" + std::to_string(s.height),
          "-framerate",
          FormatFps(s.fps),
          "-i",
          "pipe:0",
          "-an",
          "-c:v",
          "libx264",
          "-preset",
          s.preset,
          "-crf",
          std::to_string(s.crf),
          "-pix_fmt",
          "yuv420p",
          "-movflags",
          "+faststart",
          "-f",
          "mp4",
          output};
}

Mp4Writer::Mp4Writer(const std::string& path, const Mp4Settings& settings)
    : path_(path), width_(settings.width), height_(settings.height), rows_(settings.height) {
  if (settings.width % 2 != 0 || settings.height % 2 != 0) {
    throw BadInputError(
        "render.width and render.height must be even for MP4 (yuv420p), "
        "got " +
        std::to_string(settings.width) + "x" + std::to_string(settings.height));
  }
  if (fs::path(path).filename().empty()) {
    throw BadInputError("MP4 output '" + path + "' names no file");
  }
  // Through a symlink, its file is replaced and the link stays.
  const fs::path out(FollowSymlinks(path));
  target_ = out.string();
  std::error_code ec;
  if (fs::is_directory(out, ec)) {
    throw BadInputError("MP4 output '" + path + "' is a directory");
  }
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  PrepareOutputDirectory(dir.string(), "MP4 output");
  // A hidden name of this process beside the output: the rename at the end stays on one file
  // system, a reader of `path` never sees a half-written video, and the next render of `path`
  // removes it if a kill left it.
  const std::string hidden = (dir / HiddenName(out.filename().string(), "")).string();
  RemoveDeadTemps(hidden);
  temp_ = TempName(hidden);
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw BadInputError("MP4 output: cannot create a file in '" + dir.string() +
                        "': " + std::strerror(errno));
  }
  close(fd);
  try {
    ffmpeg_ = std::make_unique<Subprocess>(FfmpegArguments(settings, temp_), /*pipe_stdin=*/true,
                                           /*capture_stdout=*/false);
  } catch (const BadInputError& e) {
    fs::remove(temp_, ec);
    throw BadInputError("render.ffmpeg: " + std::string(e.what()));
  } catch (...) {
    fs::remove(temp_, ec);
    throw;
  }
}

Mp4Writer::~Mp4Writer() {
  if (finished_) return;
  if (ffmpeg_) ffmpeg_->Kill();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void Mp4Writer::Fail(const std::string& what) {
  const ProcessResult result = ffmpeg_->Wait();
  throw std::runtime_error(what + ": ffmpeg (" + ffmpeg_->program() + ") " + result.Describe());
}

void Mp4Writer::Write(const uint8_t* rgb) {
  // The rows in reverse: ffmpeg reads the frame top first straight from our buffer.
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    rows_[y].iov_base = const_cast<uint8_t*>(rgb + row * (height_ - 1 - y));
    rows_[y].iov_len = row;
  }
  if (!ffmpeg_->WriteVector(rows_.data(), height_)) Fail("encoding " + path_);
}

void Mp4Writer::Finish() {
  const ProcessResult result = ffmpeg_->Wait();
  if (!result.ok()) {
    throw std::runtime_error("encoding " + path_ + ": ffmpeg (" + ffmpeg_->program() + ") " +
                             result.Describe());
  }
  // ffmpeg exits 0 even when it could not write the file (a full disk: "Error writing trailer");
  // at -loglevel error anything it says is an error.
  if (!result.err.empty()) {
    throw std::runtime_error("encoding " + path_ + ": ffmpeg (" + ffmpeg_->program() +
                             ") exited 0 but reported: " + result.err);
  }
  std::error_code ec;
  // A program that exits 0 without encoding (a wrong render.ffmpeg) must not leave an empty video.
  if (fs::file_size(temp_, ec) == 0 || ec) {
    throw std::runtime_error("encoding " + path_ + ": ffmpeg (" + ffmpeg_->program() +
                             ") exited 0 but wrote no video");
  }
  SyncToDisk(temp_);
  fs::rename(temp_, target_, ec);
  if (ec) throw std::runtime_error("cannot rename " + temp_ + " to " + path_ + ": " + ec.message());
  finished_ = true;
}

}  // namespace airpilot::render
