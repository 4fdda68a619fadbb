#include "experiments/sweep/progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace airpilot {
namespace {

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

SweepProgress::SweepProgress(std::FILE* out, bool terminal, int runs_total, int runs_done,
                             double interval_s)
    : out_(out),
      terminal_(terminal),
      total_(runs_total),
      done_at_start_(runs_done),
      interval_s_(interval_s),
      started_(std::chrono::steady_clock::now()),
      last_draw_(started_) {}

std::string SweepProgress::Bar(double fraction, int width) {
  const int filled = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + "]";
}

std::string SweepProgress::Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

void SweepProgress::RunStarted(const std::string& id, const std::string& label) {
  Active a;
  a.label = label;
  a.started = a.phase_started = std::chrono::steady_clock::now();
  active_[id] = a;
  Draw();
}

void SweepProgress::RunProgress(const std::string& id, const std::string& phase, long done,
                                long total) {
  auto it = active_.find(id);
  if (it == active_.end()) return;
  if (it->second.phase != phase) {
    it->second.phase = phase;
    it->second.phase_started = std::chrono::steady_clock::now();
  }
  it->second.done = done;
  it->second.total = total;
  Draw();
}

void SweepProgress::RunEnded(const std::string& id, bool ok) {
  active_.erase(id);
  ++done_;
  if (!ok) ++failed_;
  Draw(!terminal_ && done_ + done_at_start_ == total_);
}

std::string SweepProgress::SweepLine() const {
  const int finished = done_at_start_ + done_;
  const double elapsed = Since(started_);
  const double rate = done_ > 0 ? done_ / elapsed : 0.0;  // runs per second, this session
  const double eta = rate > 0 ? (total_ - finished) / rate : NAN;
  return fmt::format(
      "sweep {} {}/{} runs ({} failed, {} running)  {:.2f} runs/min  elapsed {}  ETA {}",
      Bar(total_ ? double(finished) / total_ : 1.0, 24), finished, total_, failed_, active_.size(),
      60 * rate, Duration(elapsed), Duration(eta));
}

std::string SweepProgress::RunLine(const Active& a) const {
  const double t = Since(a.phase_started);
  const double fraction = a.total > 0 ? double(a.done) / a.total : 0.0;
  const double rate = t > 0 ? a.done / t : 0.0;
  const double eta = rate > 0 ? (a.total - a.done) / rate : NAN;
  return fmt::format("  {:<40} {:<8} {} {}/{}  {:.0f}/s  ETA {}", a.label, a.phase,
                     Bar(fraction, 16), a.done, a.total, rate, Duration(eta));
}

void SweepProgress::Clear() {
  if (!terminal_ || drawn_lines_ == 0) return;
  // Up to the first line of the block, then clear to the end of the screen.
  fmt::print(out_, "\033[{}A\r\033[J", drawn_lines_);
  drawn_lines_ = 0;
  std::fflush(out_);
}

void SweepProgress::Draw(bool force) {
  const double since = Since(last_draw_);
  if (terminal_) {
    if (!force && since < 0.1) return;  // at most 10 redraws a second
    Clear();
    std::string block = SweepLine() + "\n";
    for (const auto& [id, a] : active_) block += RunLine(a) + "\n";
    fmt::print(out_, "{}", block);
    drawn_lines_ = 1 + static_cast<int>(active_.size());
  } else {
    if (!force && since < interval_s_) return;
    fmt::print(out_, "{}\n", SweepLine());
    for (const auto& [id, a] : active_) fmt::print(out_, "{}\n", RunLine(a));
  }
  std::fflush(out_);
  last_draw_ = std::chrono::steady_clock::now();
}

}  // namespace airpilot
