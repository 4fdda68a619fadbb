// FrameQueue: the render thread fills one of a few reused frame buffers and submits it -> a
// writer thread hands each frame, in order, to every FrameSink -> the buffer is free again.
// Rendering and writing (PNG compression, the ffmpeg pipe) overlap; memory stays at `depth`
// frames whatever the length of the video.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "envs/render/frame_writers.h"

namespace airpilot::render {

class FrameQueue {
 public:
  FrameQueue(size_t frame_bytes, int depth, std::vector<std::unique_ptr<FrameSink>> sinks);
  // Unfinished (an exception, or no Finish()): stops the writer and destroys the sinks, which
  // removes what they wrote.
  ~FrameQueue();
  FrameQueue(const FrameQueue&) = delete;
  FrameQueue& operator=(const FrameQueue&) = delete;

  // A free buffer of frame_bytes to fill (waits while all are queued). Rethrows a writer error.
  uint8_t* Acquire();
  // Queues the buffer from the last Acquire().
  void Submit();
  // Waits until every frame is written, then finishes every sink (renames to final names).
  // Rethrows the first error of the writer or of a sink.
  void Finish();
  int written() const;

 private:
  void Run();  // the writer thread

  std::vector<std::unique_ptr<FrameSink>> sinks_;
  std::vector<std::vector<uint8_t>> buffers_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<int> free_, queued_;
  int acquired_ = -1;
  int written_ = 0;
  bool closing_ = false;
  bool finished_ = false;
  std::exception_ptr error_;
  std::thread writer_;
};

}  // namespace airpilot::render
