// ThreadPool: ParallelFor(n, fn) -> fn(i) for every i in [0, n) on persistent workers plus the
// calling thread. Which thread runs which i does not matter to callers whose fn(i) touches only
// item i, so results do not depend on the thread count.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace airpilot::core {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);  // threads >= 1; threads - 1 workers are started
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // Blocks until fn(i) has returned for every i. fn must not throw.
  void ParallelFor(int n, const std::function<void(int)>& fn);

 private:
  void WorkerLoop();
  void RunItems();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  std::atomic<int> next_{0};
  std::atomic<int> generation_{0};
  std::atomic<int> busy_workers_{0};
  bool stop_ = false;
};

}  // namespace airpilot::core
