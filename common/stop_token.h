// Stop token: whoever owns a long job (the command's signal handler, a test, a GUI) -> Request()
// -> the job's loop polls requested() and winds down cleanly. No process-wide state: each job
// gets its own token, so two jobs in one process stop independently.
#pragma once

#include <atomic>

namespace airpilot {

class StopToken {
 public:
  // Safe to call from a signal handler (a lock-free atomic store). `signal` is the signal that
  // asked for the stop, for the messages and the exit status; 0 when no signal did.
  void Request(int signal = 0) {
    signal_.store(signal, std::memory_order_relaxed);
    requested_.store(true, std::memory_order_release);
  }
  bool requested() const { return requested_.load(std::memory_order_acquire); }
  int signal() const { return signal_.load(std::memory_order_relaxed); }

 private:
  static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
                "Request() must be async-signal-safe");
  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
};

}  // namespace airpilot
