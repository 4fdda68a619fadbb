#include "envs/render/frame_queue.h"

#include <stdexcept>

#include "common/process.h"

namespace airpilot::render {

FrameQueue::FrameQueue(size_t frame_bytes, int depth, std::vector<std::unique_ptr<FrameSink>> sinks)
    : sinks_(std::move(sinks)) {
  if (depth < 1) throw std::logic_error("FrameQueue needs at least one buffer");
  for (int i = 0; i < depth; ++i) {
    buffers_.emplace_back(frame_bytes);
    free_.push_back(i);
  }
  writer_ = std::thread([this] { Run(); });
}

FrameQueue::~FrameQueue() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    queued_.clear();  // unfinished: what is still queued is not written
  }
  changed_.notify_all();
  if (!finished_) {
    for (auto& sink : sinks_) sink->Abort();  // a write blocked on a pipe returns
  }
  if (writer_.joinable()) writer_.join();
}

uint8_t* FrameQueue::Acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !free_.empty() || error_; });
  if (error_) std::rethrow_exception(error_);
  acquired_ = free_.front();
  free_.pop_front();
  return buffers_[acquired_].data();
}

void FrameQueue::Submit() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (acquired_ < 0) throw std::logic_error("FrameQueue::Submit without Acquire");
    queued_.push_back(acquired_);
    acquired_ = -1;
  }
  changed_.notify_all();
}

void FrameQueue::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  if (writer_.joinable()) writer_.join();
  if (error_) std::rethrow_exception(error_);
  for (auto& sink : sinks_) sink->Finish();
  finished_ = true;
}

int FrameQueue::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void FrameQueue::Run() {
  // The writer is the thread that writes to ffmpeg's pipe: with SIGPIPE blocked, an ffmpeg that
  // died makes write() fail with EPIPE (reported with ffmpeg's stderr) instead of killing us.
  SigpipeBlocker no_sigpipe;
  for (;;) {
    int index;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return !queued_.empty() || closing_; });
      if (queued_.empty()) return;  // closing and drained
      index = queued_.front();
      queued_.pop_front();
    }
    try {
      for (auto& sink : sinks_) sink->Write(buffers_[index].data());
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      queued_.clear();
      changed_.notify_all();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_.push_back(index);
      ++written_;
    }
    changed_.notify_all();
  }
}

}  // namespace airpilot::render
