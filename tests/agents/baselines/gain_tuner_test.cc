#include "agents/baselines/gain_tuner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"

namespace airpilot::agents {
namespace {

const Gains kLo = {0.1, 0.0, 0.0};
const Gains kHi = {3.0, 0.3, 2.0};

double Bowl(const Gains& g) {
  return -(std::pow(g[0] - 1.7, 2) + 10 * std::pow(g[1] - 0.05, 2) + std::pow(g[2] - 0.6, 2));
}

TEST(GainTunerTest, FindsTheOptimumOfASmoothScore) {
  GainTunerParams p;
  p.budget = 400;
  const GainTunerResult r = TuneGains(Bowl, kLo, kHi, {1.0, 0.0, 0.2}, p);
  EXPECT_NEAR(r.best[0], 1.7, 0.05);
  EXPECT_NEAR(r.best[1], 0.05, 0.02);
  EXPECT_NEAR(r.best[2], 0.6, 0.05);
  EXPECT_EQ(r.evaluations, 400);
}

TEST(GainTunerTest, NeverWorseThanTheStartAndWithinBounds) {
  // A score that punishes everything but the start point: the start must come back.
  const Gains start = {1.0, 0.0, 0.2};
  int calls = 0;
  const auto spike = [&](const Gains& g) {
    ++calls;
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(g[i], kLo[i]);
      EXPECT_LE(g[i], kHi[i]);
    }
    return g == start ? 1.0 : 0.0;
  };
  GainTunerParams p;
  p.budget = 50;
  const GainTunerResult r = TuneGains(spike, kLo, kHi, start, p);
  EXPECT_EQ(r.best, start);
  EXPECT_EQ(r.best_score, 1.0);
  EXPECT_EQ(calls, 50);
  for (size_t k = 1; k < r.generation_best.size(); ++k) {
    EXPECT_GE(r.generation_best[k], r.generation_best[k - 1]);
  }
}

TEST(GainTunerTest, SameSeedSameAnswer) {
  GainTunerParams p;
  p.budget = 100;
  p.seed = 3;
  EXPECT_EQ(TuneGains(Bowl, kLo, kHi, {1, 0, 0}, p).best,
            TuneGains(Bowl, kLo, kHi, {1, 0, 0}, p).best);
}

TEST(GainTunerTest, RejectsBadSettings) {
  GainTunerParams p;
  p.elites = 20;
  EXPECT_THROW(TuneGains(Bowl, kLo, kHi, {1, 0, 0}, p), airpilot::BadInputError);
}

}  // namespace
}  // namespace airpilot::agents
