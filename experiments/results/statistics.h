// Statistics over seeds: values -> mean, sample standard deviation and the half-width of the
// two-sided 95 % Student-t confidence interval of the mean (what the report and figures show).
#pragma once

#include <vector>

namespace airpilot::stats {

struct MeanCi {
  double mean = 0.0;
  double ci95 = 0.0;  // half-width; NaN with fewer than 2 values
  int n = 0;  // finite values used (non-finite ones, e.g. an infinite settling time, are left out)
};

MeanCi MeanWithCi95(const std::vector<double>& values);

// The q-quantile (q in [0, 1]) by nearest rank: the smallest value with at least q of the values
// at or below it (q = 0: the smallest, 1: the largest); NaN for no values.
double NearestRankQuantile(std::vector<double> values, double q);

// The p-quantile of Student's t with df degrees of freedom (p in (0, 1), df >= 1).
double StudentTQuantile(double p, double df);

// The regularised incomplete beta function I_x(a, b).
double IncompleteBeta(double a, double b, double x);

}  // namespace airpilot::stats
