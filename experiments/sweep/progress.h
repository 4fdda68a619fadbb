// Progress: the scheduler's events (run started, run progress, run ended) -> on a terminal, a
// redrawn block of bars (the sweep's, then one per running run) with rate and ETA; elsewhere
// plain lines at most every `interval_s`. Writes to one FILE (stderr).
#pragma once

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

namespace airpilot {

class SweepProgress {
 public:
  SweepProgress(std::FILE* out, bool terminal, int runs_total, int runs_done,
                double interval_s = 10.0);

  void RunStarted(const std::string& id, const std::string& label);
  void RunProgress(const std::string& id, const std::string& phase, long done, long total);
  void RunEnded(const std::string& id, bool ok);
  // Removes the bars from the terminal (before a log line or at the end) until the next Draw.
  void Clear();
  void Draw(bool force = false);

  static std::string Bar(double fraction, int width);
  static std::string Duration(double seconds);

 private:
  struct Active {
    std::string label, phase;
    long done = 0, total = 0;
    std::chrono::steady_clock::time_point started, phase_started;
  };
  std::string SweepLine() const;
  std::string RunLine(const Active& a) const;

  std::FILE* out_;
  bool terminal_;
  int total_, done_at_start_, done_ = 0, failed_ = 0;
  double interval_s_;
  std::map<std::string, Active> active_;
  std::chrono::steady_clock::time_point started_, last_draw_;
  int drawn_lines_ = 0;
};

}  // namespace airpilot
