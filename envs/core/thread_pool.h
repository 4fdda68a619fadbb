// ThreadPool: ParallelFor(n, fn) -> fn(i) for every i in [0, n) on persistent workers plus the
// calling thread. Which thread runs which i does not matter to callers whose fn(i) touches only
// item i, so results do not depend on the thread count. An exception thrown by fn(i) (a MuJoCo
// error, on any thread) stops the items not yet started and is rethrown on the calling thread.
// A pool used in a child after fork() (whose workers did not survive the fork) starts new
// workers there first, so the child steps on with the same numbers.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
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

  int threads() const { return threads_; }
  // Blocks until fn(i) has returned (or thrown) for every i started; rethrows the first
  // exception thrown.
  void ParallelFor(int n, const std::function<void(int)>& fn);

 private:
  // The workers and what they share with the caller: one set per process that uses the pool.
  struct Workers {
    std::vector<std::thread> threads;
    std::mutex mutex;
    std::condition_variable start_cv, done_cv;
    const std::function<void(int)>* fn = nullptr;
    int n = 0;
    std::atomic<int> next{0};
    std::atomic<int> generation{0};
    std::atomic<int> busy{0};
    bool stop = false;
    std::exception_ptr error;  // the first exception of this ParallelFor (under mutex)
  };
  void Start();
  bool Forked() const;  // true in a child after fork(): workers_ are the parent's
  static void WorkerLoop(Workers& w);
  static void RunItems(Workers& w);

  int threads_;
  pid_t pid_;                 // of the process whose workers_ run
  int* fork_mark_ = nullptr;  // 1, on a page the kernel zeroes in a child; null: use pid_
  std::unique_ptr<Workers> workers_;
};

}  // namespace airpilot::core
