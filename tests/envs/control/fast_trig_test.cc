#include "envs/control/fast_trig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace airpilot::control {
namespace {

// Within 2 ulp of libm (relative, with an absolute floor for results near zero).
void ExpectClose(double ours, double libm, const char* what, double at) {
  const double tolerance = 4.5e-16 * std::fabs(libm) + 1e-300;
  ASSERT_LE(std::fabs(ours - libm), tolerance) << what << " at " << at;
}

TEST(FastTrigTest, Atan2MatchesLibmOverTheRightHalfPlane) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI_2, M_PI_2);
  std::uniform_real_distribution<double> scale(0.04, 3.0);
  for (int i = 0; i < 200000; ++i) {
    // Every branch: tiny angles (the series), up to 0.66, the pi/4 band and beyond tan(3pi/8).
    double a = angle(rng);
    if (i % 3 == 0) a *= 0.02;
    if (i % 7 == 0) a *= 1e-6;
    const double r = scale(rng);
    const double y = r * std::sin(a), x = r * std::cos(a);
    ExpectClose(Atan2RightHalfPlane(y, x), std::atan2(y, x), "atan2", a);
  }
  // The branch boundaries themselves, and the axes.
  for (const double t : {0.015625, 0.66, 2.41421356237309504880}) {
    for (const double eps : {-1e-12, 0.0, 1e-12}) {
      ExpectClose(Atan2RightHalfPlane(t + eps, 1.0), std::atan2(t + eps, 1.0), "atan2", t);
      ExpectClose(Atan2RightHalfPlane(-(t + eps), 1.0), std::atan2(-(t + eps), 1.0), "atan2", t);
    }
  }
  EXPECT_EQ(Atan2RightHalfPlane(0.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(Atan2RightHalfPlane(1.0, 0.0), M_PI_2);
  EXPECT_DOUBLE_EQ(Atan2RightHalfPlane(-1.0, 0.0), -M_PI_2);
}

TEST(FastTrigTest, SinCosMatchLibmUpToAQuarterTurn) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> angle(-M_PI_2, M_PI_2);
  for (int i = 0; i < 200000; ++i) {
    double a = angle(rng);
    if (i % 3 == 0) a *= 0.02;
    if (i % 7 == 0) a *= 1e-6;
    double s, c;
    SinCosQuarterTurn(a, s, c);
    ExpectClose(s, std::sin(a), "sin", a);
    // cos near pi/2 is small: an absolute bound there, as libm's own result is rounded too.
    ASSERT_LE(std::fabs(c - std::cos(a)), 2.3e-16) << "cos at " << a;
  }
  for (const double a : {0.015625, M_PI_4, M_PI_2}) {
    for (const double sign : {-1.0, 1.0}) {
      double s, c;
      SinCosQuarterTurn(sign * a, s, c);
      ExpectClose(s, std::sin(sign * a), "sin", sign * a);
      ASSERT_LE(std::fabs(c - std::cos(sign * a)), 2.3e-16) << "cos at " << sign * a;
    }
  }
}

}  // namespace
}  // namespace airpilot::control
