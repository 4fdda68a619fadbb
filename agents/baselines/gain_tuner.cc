#include "agents/baselines/gain_tuner.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/errors.h"
#include "common/rng.h"

namespace airpilot::agents {

GainTunerResult TuneGains(const std::function<double(const Gains&)>& score, const Gains& lo,
                          const Gains& hi, const Gains& start, const GainTunerParams& p) {
  if (p.population < 2 || p.elites < 1 || p.elites > p.population || p.budget < 1) {
    throw BadInputError(
        "gain tuner: need population >= 2, 1 <= elites <= population, "
        "budget >= 1");
  }
  Rng rng(p.seed);
  GainTunerResult result;
  result.best = start;
  result.best_score = score(start);
  result.evaluations = 1;
  Gains mean = start, std{};
  for (int i = 0; i < 3; ++i) std[i] = p.initial_std * (hi[i] - lo[i]);

  std::vector<Gains> candidates(p.population);
  std::vector<double> scores(p.population);
  std::vector<int> order(p.population);
  while (result.evaluations < p.budget) {
    const int n = std::min(p.population, p.budget - result.evaluations);
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < 3; ++i) {
        candidates[k][i] = std::clamp(rng.Normal(mean[i], std[i]), lo[i], hi[i]);
      }
      scores[k] = score(candidates[k]);
      ++result.evaluations;
      // Ties keep the earlier answer: the start point wins against an equal candidate.
      if (scores[k] > result.best_score) {
        result.best_score = scores[k];
        result.best = candidates[k];
      }
    }
    result.generation_best.push_back(result.best_score);
    if (n < p.elites) break;
    std::iota(order.begin(), order.begin() + n, 0);
    std::stable_sort(order.begin(), order.begin() + n,
                     [&](int a, int b) { return scores[a] > scores[b]; });
    for (int i = 0; i < 3; ++i) {
      double m = 0.0, v = 0.0;
      for (int e = 0; e < p.elites; ++e) m += candidates[order[e]][i];
      m /= p.elites;
      for (int e = 0; e < p.elites; ++e) v += std::pow(candidates[order[e]][i] - m, 2);
      mean[i] = m;
      std[i] = std::max(std::sqrt(v / p.elites), p.min_std * (hi[i] - lo[i]));
    }
  }
  return result;
}

}  // namespace airpilot::agents
