// StopSignals: while one lives, SIGINT and SIGTERM set a flag (the signal's number) instead of
// killing the process, so that a command that talks to a vehicle (`sitl`, `fly`) ends its
// work cleanly; the old handlers come back when it dies. One at a time.
#pragma once

#include <signal.h>

#include <atomic>

namespace airpilot {

class StopSignals {
 public:
  StopSignals() {
    flag() = 0;
    struct sigaction action {};
    action.sa_handler = [](int signal) { flag() = signal; };
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // 0 until a signal came, then its number.
  static std::atomic<int>& flag() {
    static std::atomic<int> signal{0};
    return signal;
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

}  // namespace airpilot
