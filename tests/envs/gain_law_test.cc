// The gain law alone (envs/gain_law.h, common/pid_gains.h): Eq. 5/6 term by term and Eq. 7 in
// both readings, on hand-computed numbers, so that a dropped "+1" or a swapped gain fails here.
#include "envs/gain_law.h"

#include <gtest/gtest.h>

#include <cmath>

namespace airpilot {
namespace {

using Eigen::Vector3d;

TEST(GainLawTest, PidLawWeighsEachTermByItsOwnGain) {
  const PidGains g{2.0, 0.5, 0.25};  // Kp, Ki, Kd all different: a swap changes the result
  const Vector3d e(1.0, 0.0, 0.0), rate(0.0, 1.0, 0.0), integral(0.0, 0.0, 1.0);
  EXPECT_EQ(PidLaw<Vector3d>(g, e, rate, integral), Vector3d(2.0, 0.25, 0.5));
  EXPECT_DOUBLE_EQ(PidLaw<double>(g, 1.0, 1.0, 1.0), 2.75);
}

TEST(GainLawTest, VectorNormalisationIsVOverNormPlusOne) {
  // |v| = 3 at L = 1: 3 / (3 + 1) = 0.75 m/s along v.
  const Vector3d v = NormalizeVelocity(Vector3d(0.0, 3.0, 0.0), 1.0);
  EXPECT_NEAR(v.y(), 0.75, 1e-15);
  EXPECT_EQ(v.x(), 0.0);
  // The direction is kept on a diagonal, and the speed stays below L.
  const Vector3d d = NormalizeVelocity(Vector3d(4.0, 4.0, 0.0), 1.0);
  EXPECT_NEAR(d.x(), d.y(), 1e-15);
  EXPECT_NEAR(d.norm(), std::sqrt(32.0) / (std::sqrt(32.0) + 1.0), 1e-15);
  // L scales both the limit and the knee: v L / (|v| + L).
  EXPECT_NEAR(NormalizeVelocity(Vector3d(2.0, 0.0, 0.0), 2.0).x(), 1.0, 1e-15);
}

TEST(GainLawTest, PerAxisNormalisationActsOnEachComponent) {
  const Vector3d v = NormalizeVelocity(Vector3d(4.0, -4.0, 1.0), 1.0, VelocityNorm::kPerAxis);
  EXPECT_NEAR(v.x(), 0.8, 1e-15);
  EXPECT_NEAR(v.y(), -0.8, 1e-15);
  EXPECT_NEAR(v.z(), 0.5, 1e-15);
  // On the (5, 5) diagonal the per-axis reading flies faster than 1 m/s; the vector one cannot.
  const Vector3d diag(50.0, 50.0, 0.0);
  EXPECT_GT(NormalizeVelocity(diag, 1.0, VelocityNorm::kPerAxis).norm(), 1.35);
  EXPECT_LT(NormalizeVelocity(diag, 1.0, VelocityNorm::kVector).norm(), 1.0);
  // On an axis the two readings agree.
  EXPECT_EQ(NormalizeVelocity(Vector3d(3, 0, 0), 1.0, VelocityNorm::kPerAxis),
            NormalizeVelocity(Vector3d(3, 0, 0), 1.0, VelocityNorm::kVector));
}

TEST(GainLawTest, PerAxisNormalisationScalesWithTheLimit) {
  // v_i L / (|v_i| + L) at L = 2: the knee moves with the limit, as in the vector reading.
  const Vector3d v = NormalizeVelocity(Vector3d(2.0, -6.0, 0.0), 2.0, VelocityNorm::kPerAxis);
  EXPECT_NEAR(v.x(), 1.0, 1e-15);
  EXPECT_NEAR(v.y(), -1.5, 1e-15);
  EXPECT_EQ(v.z(), 0.0);
}

TEST(GainLawTest, GainLawVelocityOnHandComputedNumbers) {
  // Eq. 6 gives (Kp e_x, Kd rate_y, Ki int_z) = (2, 3, 6), |.| = 7; Eq. 7: / (7 + 1). A Ki <-> Kd
  // swap gives (2, 6, 3) / 8, a dropped +1 gives / 7.
  const PidGains g{2.0, 6.0, 3.0};  // Kp, Ki, Kd
  const Vector3d v =
      GainLawVelocity(g, Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1), 1.0);
  EXPECT_DOUBLE_EQ(v.x(), 0.25);
  EXPECT_DOUBLE_EQ(v.y(), 0.375);
  EXPECT_DOUBLE_EQ(v.z(), 0.75);
  // Per axis: 2 / 3, 3 / 4, 6 / 7.
  const Vector3d a = GainLawVelocity(g, Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1),
                                     1.0, VelocityNorm::kPerAxis);
  EXPECT_DOUBLE_EQ(a.x(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.y(), 0.75);
  EXPECT_DOUBLE_EQ(a.z(), 6.0 / 7.0);
}

TEST(GainLawTest, GainLawVelocityIsEq6ThenEq7) {
  const PidGains g{1.5, 0.2, 0.6};
  const Vector3d e(3.0, -1.0, 0.5), rate(-0.4, 0.1, 0.0), integral(0.3, 0.0, -0.2);
  const Vector3d raw = 1.5 * e + 0.6 * rate + 0.2 * integral;
  EXPECT_TRUE(GainLawVelocity(g, e, rate, integral, 1.0).isApprox(raw / (raw.norm() + 1.0)));
  const Vector3d per_axis = raw.array() / (raw.array().abs() + 1.0);
  EXPECT_TRUE(
      GainLawVelocity(g, e, rate, integral, 1.0, VelocityNorm::kPerAxis).isApprox(per_axis));
}

}  // namespace
}  // namespace airpilot
