// GainTuner: a score of (Kp, Ki, Kd) + their bounds + an episode budget -> the cross-entropy
// method over the box -> the best gains seen. The "fine-tuned PID" baseline; the caller decides
// what a score is (higher is better) and flies the episodes.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace airpilot::agents {

using Gains = std::array<double, 3>;  // Kp, Ki, Kd

struct GainTunerParams {
  int population = 16;        // candidates per generation
  int elites = 4;             // best candidates the next distribution is fitted to
  int budget = 160;           // score evaluations in all (each is the caller's set of episodes)
  double initial_std = 0.25;  // as a fraction of each bound's width
  double min_std = 0.01;      // floor, as a fraction of the width, so the search never freezes
  uint64_t seed = 0;
};

struct GainTunerResult {
  Gains best{};
  double best_score = 0.0;
  int evaluations = 0;
  std::vector<double> generation_best;  // best score so far after each generation
};

// Searches [lo, hi] per gain. `start` is scored first and stays the answer unless a candidate
// beats it, so the result is never worse than `start` on the caller's own score.
GainTunerResult TuneGains(const std::function<double(const Gains&)>& score, const Gains& lo,
                          const Gains& hi, const Gains& start, const GainTunerParams& params);

}  // namespace airpilot::agents
