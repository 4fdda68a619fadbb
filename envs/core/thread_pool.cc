#include "envs/core/thread_pool.h"

#include <sys/mman.h>
#include <unistd.h>

namespace airpilot::core {
namespace {

// Tells the CPU this is a spin-wait, so that a hyper-threaded sibling core runs at full speed
// while we poll (and power is saved).
inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Spin this many polls before sleeping. An agent step of a few envs lasts tens of microseconds,
// less than a futex sleep and wake-up on a loaded VM, so both sides poll first.
constexpr int kSpinPolls = 1 << 14;

// The fork check costs one load: a page that the kernel hands a child after fork() zeroed
// (MADV_WIPEONFORK, Linux 4.14). Where the kernel refuses, null, and getpid() is compared instead
// (a system call, half a microsecond on a VM).
int* WipedOnForkPage() {
#ifdef MADV_WIPEONFORK
  const long size = sysconf(_SC_PAGESIZE);
  void* page = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (page == MAP_FAILED) return nullptr;
  if (madvise(page, size, MADV_WIPEONFORK) == 0) return static_cast<int*>(page);
  munmap(page, size);
#endif
  return nullptr;
}
}  // namespace

ThreadPool::ThreadPool(int threads) : threads_(threads < 1 ? 1 : threads), pid_(getpid()) {
  if (threads_ > 1) fork_mark_ = WipedOnForkPage();
  Start();
}

void ThreadPool::Start() {
  workers_ = std::make_unique<Workers>();
  Workers& w = *workers_;
  for (int i = 1; i < threads_; ++i) w.threads.emplace_back([&w] { WorkerLoop(w); });
  pid_ = getpid();
  if (fork_mark_) *fork_mark_ = 1;
}

bool ThreadPool::Forked() const { return fork_mark_ ? *fork_mark_ != 1 : getpid() != pid_; }

ThreadPool::~ThreadPool() {
  if (threads_ == 1) return;
  const bool forked = Forked();
  if (fork_mark_) munmap(fork_mark_, sysconf(_SC_PAGESIZE));
  // In a child after fork() the workers never ran here: nothing to stop or join.
  if (forked) {
    (void)workers_.release();  // see ParallelFor
    return;
  }
  Workers& w = *workers_;
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    w.stop = true;
    w.generation.fetch_add(1, std::memory_order_release);
  }
  w.start_cv.notify_all();
  for (std::thread& t : w.threads) t.join();
}

void ThreadPool::RunItems(Workers& w) {
  for (int i = w.next.fetch_add(1, std::memory_order_relaxed); i < w.n;
       i = w.next.fetch_add(1, std::memory_order_relaxed)) {
    try {
      (*w.fn)(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(w.mutex);
      if (!w.error) w.error = std::current_exception();
      w.next.store(w.n, std::memory_order_relaxed);  // start no more items
    }
  }
}

void ThreadPool::ParallelFor(int n, const std::function<void(int)>& fn) {
  if (threads_ == 1 || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  // fork() copies only the calling thread: the workers, and the state of the mutex and the
  // condition variables they were waiting on, are the parent's. Their copies are left as they
  // are (neither joined nor destroyed: a std::thread of no thread terminates the process when
  // destroyed), a few hundred bytes, and the child gets workers of its own.
  if (Forked()) {
    (void)workers_.release();
    Start();
  }
  Workers& w = *workers_;
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    w.fn = &fn;
    w.n = n;
    w.error = nullptr;
    w.next.store(0, std::memory_order_relaxed);
    w.busy.store(static_cast<int>(w.threads.size()), std::memory_order_relaxed);
    w.generation.fetch_add(1, std::memory_order_release);
  }
  w.start_cv.notify_all();
  RunItems(w);
  for (int polls = 0; w.busy.load(std::memory_order_acquire) != 0; ++polls) {
    if (polls < kSpinPolls) {
      CpuRelax();
      continue;
    }
    std::unique_lock<std::mutex> lock(w.mutex);
    w.done_cv.wait(lock, [&w] { return w.busy.load(std::memory_order_acquire) == 0; });
  }
  w.fn = nullptr;
  std::exception_ptr error;
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    std::swap(error, w.error);
  }
  if (error) std::rethrow_exception(error);
}

void ThreadPool::WorkerLoop(Workers& w) {
  int seen = 0;
  for (;;) {
    int polls = 0;
    while (w.generation.load(std::memory_order_acquire) == seen && polls < kSpinPolls) {
      CpuRelax();
      ++polls;
    }
    {
      std::unique_lock<std::mutex> lock(w.mutex);
      w.start_cv.wait(lock, [&] { return w.generation.load(std::memory_order_acquire) != seen; });
      seen = w.generation.load(std::memory_order_acquire);
      if (w.stop) return;
    }
    RunItems(w);
    // The last worker out wakes the caller if it went to sleep; the lock orders the decrement
    // before the caller's predicate check, so the wake-up cannot be lost.
    std::lock_guard<std::mutex> lock(w.mutex);
    if (w.busy.fetch_sub(1, std::memory_order_acq_rel) == 1) w.done_cv.notify_one();
  }
}

}  // namespace airpilot::core
