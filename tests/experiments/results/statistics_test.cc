// Confidence intervals against textbook values of Student's t.
#include "experiments/results/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot::stats {
namespace {

TEST(StatisticsTest, StudentTQuantilesMatchTables) {
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.7062, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.975, 2), 4.3027, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.975, 9), 2.2622, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.975, 30), 2.0423, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.975, 1000), 1.9623, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.5, 5), 0.0, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.025, 9), -2.2622, 1e-3);
  EXPECT_THROW(StudentTQuantile(1.0, 3), std::logic_error);
  EXPECT_THROW(StudentTQuantile(0.5, 0.5), std::logic_error);
}

TEST(StatisticsTest, IncompleteBetaKnownValues) {
  EXPECT_NEAR(IncompleteBeta(1, 1, 0.3), 0.3, 1e-12);      // uniform
  EXPECT_NEAR(IncompleteBeta(2, 1, 0.5), 0.25, 1e-12);     // x^2
  EXPECT_NEAR(IncompleteBeta(0.5, 0.5, 0.5), 0.5, 1e-12);  // symmetric
  EXPECT_NEAR(IncompleteBeta(3, 5, 0.2) + IncompleteBeta(5, 3, 0.8), 1.0, 1e-12);
}

TEST(StatisticsTest, MeanAndCiOverSeeds) {
  const MeanCi m = MeanWithCi95({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(m.n, 4);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  // s = sqrt(5/3); t(0.975, 3) = 3.18245
  EXPECT_NEAR(m.ci95, 3.18245 * std::sqrt(5.0 / 3.0) / 2.0, 1e-4);
  const MeanCi with_inf = MeanWithCi95({1.0, INFINITY, 3.0});
  EXPECT_EQ(with_inf.n, 2);  // an infinite settling time is left out
  EXPECT_DOUBLE_EQ(with_inf.mean, 2.0);
  const MeanCi one = MeanWithCi95({5.0});
  EXPECT_EQ(one.n, 1);
  EXPECT_TRUE(std::isnan(one.ci95));
  EXPECT_EQ(MeanWithCi95({}).n, 0);
  EXPECT_DOUBLE_EQ(MeanWithCi95({2.0, 2.0, 2.0}).ci95, 0.0);
}

TEST(StatisticsTest, NearestRankQuantiles) {
  const std::vector<double> v = {5, 1, 4, 2, 3, 6, 7, 8, 9, 10};  // unsorted on purpose
  EXPECT_DOUBLE_EQ(NearestRankQuantile(v, 0.0), 1);
  EXPECT_DOUBLE_EQ(NearestRankQuantile(v, 0.5), 5);    // rank ceil(5) = 5
  EXPECT_DOUBLE_EQ(NearestRankQuantile(v, 0.51), 6);   // rank ceil(5.1) = 6
  EXPECT_DOUBLE_EQ(NearestRankQuantile(v, 0.99), 10);  // rank ceil(9.9) = 10
  EXPECT_DOUBLE_EQ(NearestRankQuantile(v, 1.0), 10);
  EXPECT_DOUBLE_EQ(NearestRankQuantile({7}, 0.5), 7);
  EXPECT_TRUE(std::isnan(NearestRankQuantile({}, 0.5)));
}

}  // namespace
}  // namespace airpilot::stats
