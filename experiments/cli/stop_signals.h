// StopOnSignals: while one lives, SIGINT and SIGTERM request a stop of the command's StopToken
// (with the signal's number) instead of killing the process, so that a long command (`sweep`,
// `sitl`, `fly`) ends its work cleanly; the old handlers come back when it dies. Signals are
// process-wide, so the command, not a library, holds the one piece of state the handler needs.
// One at a time.
#pragma once

#include <signal.h>

#include <atomic>

#include "common/stop_token.h"

namespace airpilot {

class StopOnSignals {
 public:
  explicit StopOnSignals(StopToken& token) {
    Current() = &token;
    struct sigaction action {};
    action.sa_handler = [](int signal) {
      if (StopToken* t = Current().load()) t->Request(signal);
    };
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopOnSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    Current() = nullptr;
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  static std::atomic<StopToken*>& Current() {
    static std::atomic<StopToken*> token{nullptr};
    return token;
  }
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace airpilot
