#include "envs/control/control_allocation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "envs/control/cascade_params.h"

namespace airpilot::control {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

ControlAllocation MakeClover() {
  const CascadeParams p;
  return ControlAllocation(QuadXGeometry(0.083, 0.083, -0.026), p.CA_ROTOR_CT, p.CA_ROTOR_KM);
}

TEST(QuadXGeometryTest, Px4MotorOrderAndDiagonalSpins) {
  const QuadGeometry g = QuadXGeometry(0.1, 0.2);
  EXPECT_EQ(g.position_frd[0], Eigen::Vector3d(0.1, 0.2, 0.0));    // 1 front right
  EXPECT_EQ(g.position_frd[1], Eigen::Vector3d(-0.1, -0.2, 0.0));  // 2 rear left
  EXPECT_EQ(g.position_frd[2], Eigen::Vector3d(0.1, -0.2, 0.0));   // 3 front left
  EXPECT_EQ(g.position_frd[3], Eigen::Vector3d(-0.1, 0.2, 0.0));   // 4 rear right
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      // Same spin exactly when the two rotors are diagonal (opposite positions).
      const bool diagonal = (g.position_frd[i] + g.position_frd[j]).norm() < 1e-12;
      EXPECT_EQ(g.spin[i] == g.spin[j], diagonal) << i << " " << j;
    }
  }
  EXPECT_EQ(g.spin[0], +1);
}

TEST(ControlAllocationTest, NormalisedMixForSquareQuad) {
  const ControlAllocation ca = MakeClover();
  const Eigen::Matrix4d& m = ca.mix();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::fabs(m(i, kRoll)), M_SQRT1_2, 1e-9);
    EXPECT_NEAR(std::fabs(m(i, kPitch)), M_SQRT1_2, 1e-9);
    EXPECT_NEAR(std::fabs(m(i, kYaw)), 1.0, 1e-9);
    EXPECT_NEAR(m(i, kThrustZ), -1.0, 1e-9);
  }
}

TEST(ControlAllocationTest, ZeroInputGivesZeroMotors) {
  ControlAllocation ca = MakeClover();
  EXPECT_EQ(ca.Allocate(Eigen::Vector3d::Zero(), 0.0), Eigen::Vector4d::Zero());
  EXPECT_TRUE(ca.torque_achieved());
  EXPECT_FALSE(ca.saturated());
}

TEST(ControlAllocationTest, HoverThrustGoesToEveryMotor) {
  ControlAllocation ca = MakeClover();
  const Eigen::Vector4d u = ca.Allocate(Eigen::Vector3d::Zero(), -0.55);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(u(i), 0.55, 1e-12);
}

TEST(ControlAllocationTest, RoundTripReproducesThrustAndTorqueWhenUnsaturated) {
  ControlAllocation ca = MakeClover();
  std::mt19937 rng(42);
  // Small enough that no motor leaves [0, 1] around 0.4-0.7 thrust.
  std::uniform_real_distribution<double> torque(-0.1, 0.1);
  std::uniform_real_distribution<double> thrust(-0.7, -0.4);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d tq(torque(rng), torque(rng), 0.5 * torque(rng));
    const double tz = thrust(rng);
    const Eigen::Vector4d u = ca.Allocate(tq, tz);
    ASSERT_TRUE(ca.torque_achieved());
    ASSERT_FALSE(ca.saturated());
    Eigen::Vector4d c;
    c << tq, tz;
    EXPECT_TRUE(ca.ControlFromMotors(u).isApprox(c, 1e-9)) << k;
    EXPECT_TRUE(ca.allocated().isApprox(c, 1e-9)) << k;
    // Physical effectiveness agrees up to the per-axis scale.
    EXPECT_TRUE((ca.effectiveness() * u).cwiseProduct(ca.scale()).isApprox(c, 1e-9));
  }
}

TEST(ControlAllocationTest, EffectivenessMatchesRotorFormula) {
  const double ct = 6.5, km = 0.05;
  const QuadGeometry g = QuadXGeometry(0.083, 0.083, -0.026);
  const ControlAllocation ca(g, ct, km);
  const Eigen::Vector3d axis(0, 0, -1);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d m = ct * g.position_frd[i].cross(axis) - ct * km * g.spin[i] * axis;
    EXPECT_TRUE(ca.effectiveness().col(i).head<3>().isApprox(m, 1e-12));
    EXPECT_NEAR(ca.effectiveness()(kThrustZ, i), -ct, 1e-12);
  }
}

TEST(ControlAllocationTest, YawTorqueSignFollowsRotorSpinForEachRotor) {
  ControlAllocation ca = MakeClover();
  const QuadGeometry g = QuadXGeometry(0.083, 0.083, -0.026);
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(0.5);
  for (int i = 0; i < 4; ++i) {
    // A counter-clockwise rotor (seen from above) drags the body clockwise: +yaw in FRD.
    EXPECT_EQ(ca.effectiveness()(kYaw, i) > 0.0, g.spin[i] > 0) << "rotor " << i + 1;
    Eigen::Vector4d u = hover;
    u(i) += 0.1;
    const double yaw = ca.ControlFromMotors(u)(kYaw) - ca.ControlFromMotors(hover)(kYaw);
    EXPECT_EQ(yaw > 0.0, g.spin[i] > 0) << "rotor " << i + 1;
  }
  // A positive yaw command speeds up the counter-clockwise rotors.
  const Eigen::Vector4d u = ca.Allocate(Eigen::Vector3d(0, 0, 0.2), -0.5);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(u(i) > 0.5, g.spin[i] > 0) << "rotor " << i + 1;
}

TEST(ControlAllocationTest, RollAndPitchSigns) {
  ControlAllocation ca = MakeClover();
  const QuadGeometry g = QuadXGeometry(0.083, 0.083, -0.026);
  // Positive roll (right side down): rotors on the left (y < 0) push harder.
  Eigen::Vector4d u = ca.Allocate(Eigen::Vector3d(0.2, 0, 0), -0.5);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(u(i) > 0.5, g.position_frd[i].y() < 0) << i;
  // Positive pitch (nose up): front rotors (x > 0) push harder.
  u = ca.Allocate(Eigen::Vector3d(0, 0.2, 0), -0.5);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(u(i) > 0.5, g.position_frd[i].x() > 0) << i;
}

TEST(ControlAllocationTest, FullThrustGivesWayToRoll) {
  ControlAllocation ca = MakeClover();
  const Eigen::Vector4d u = ca.Allocate(Eigen::Vector3d(0.3, 0, 0), -1.0);
  EXPECT_LE(u.maxCoeff(), 1.0);
  EXPECT_NEAR(ca.allocated()(kRoll), 0.3, 1e-9);  // roll kept
  EXPECT_GT(ca.allocated()(kThrustZ), -1.0);      // thrust reduced
  EXPECT_TRUE(ca.torque_achieved());
  EXPECT_TRUE(ca.saturated());
  for (int j = 0; j < 3; ++j) {
    EXPECT_FALSE(ca.saturation_positive()[j]);
    EXPECT_FALSE(ca.saturation_negative()[j]);
  }
}

TEST(ControlAllocationTest, YawGivesWayFirstAndIsFlagged) {
  ControlAllocation ca = MakeClover();
  ca.Allocate(Eigen::Vector3d(0.1, 0.0, 1.0), -0.5);
  EXPECT_NEAR(ca.allocated()(kRoll), 0.1, 1e-12);
  EXPECT_NEAR(ca.allocated()(kPitch), 0.0, 1e-12);
  EXPECT_NEAR(ca.allocated()(kThrustZ), -0.5, 1e-12);
  EXPECT_LT(ca.allocated()(kYaw), 1.0);
  EXPECT_GT(ca.allocated()(kYaw), 0.3);
  EXPECT_TRUE(ca.saturation_positive()[kYaw]);
  EXPECT_FALSE(ca.saturation_negative()[kYaw]);
  for (int j : {kRoll, kPitch}) {
    EXPECT_FALSE(ca.saturation_positive()[j]);
    EXPECT_FALSE(ca.saturation_negative()[j]);
  }
  // Larger roll and pitch as well: yaw still takes nearly all of the loss; the final clip may
  // cost roll/pitch a little, as in PX4.
  ca.Allocate(Eigen::Vector3d(0.3, -0.2, 1.0), -0.5);
  EXPECT_NEAR(ca.allocated()(kRoll), 0.3, 0.01);
  EXPECT_NEAR(ca.allocated()(kPitch), -0.2, 0.01);
  EXPECT_LT(ca.allocated()(kYaw), 0.7);
  // Negative yaw: negative flag.
  ca.Allocate(Eigen::Vector3d(0, 0, -1.0), -0.5);
  EXPECT_TRUE(ca.saturation_negative()[kYaw]);
  EXPECT_FALSE(ca.saturation_positive()[kYaw]);
}

TEST(ControlAllocationTest, LowThrustIsNotRaisedRollIsReducedAndFlagged) {
  ControlAllocation ca = MakeClover();
  const Eigen::Vector4d u = ca.Allocate(Eigen::Vector3d(-0.5, 0, 0), -0.1);
  EXPECT_GE(u.minCoeff(), 0.0);
  EXPECT_GE(ca.allocated()(kThrustZ), -0.1 - 1e-9);  // no more thrust than asked (air mode off)
  EXPECT_GT(ca.allocated()(kRoll), -0.5);
  EXPECT_TRUE(ca.saturation_negative()[kRoll]);
  EXPECT_FALSE(ca.saturation_positive()[kRoll]);
}

TEST(ControlAllocationTest, MotorsAlwaysInRangeAndFinite) {
  ControlAllocation ca = MakeClover();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector4d u = ca.Allocate(Eigen::Vector3d(d(rng), d(rng), d(rng)), d(rng));
    ASSERT_TRUE(u.allFinite());
    ASSERT_GE(u.minCoeff(), 0.0);
    ASSERT_LE(u.maxCoeff(), 1.0);
  }
}

TEST(ControlAllocationTest, NonFiniteInputCountsAsZero) {
  ControlAllocation ca = MakeClover();
  EXPECT_EQ(ca.Allocate(Eigen::Vector3d(kNan, 0, 0), kNan), Eigen::Vector4d::Zero());
  const Eigen::Vector4d u = ca.Allocate(Eigen::Vector3d(kNan, INFINITY, 0), -0.5);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(u(i), 0.5, 1e-12);
}

TEST(ControlAllocationTest, AsymmetricGeometryStillRoundTrips) {
  // Longer arms sideways (like the Iris): roll and pitch share one scale.
  ControlAllocation ca(QuadXGeometry(0.13, 0.22), 6.5, 0.05);
  const Eigen::Vector4d u = ca.Allocate(Eigen::Vector3d(0.1, 0.1, 0.05), -0.5);
  Eigen::Vector4d c;
  c << 0.1, 0.1, 0.05, -0.5;
  EXPECT_TRUE(ca.ControlFromMotors(u).isApprox(c, 1e-9));
  EXPECT_NEAR(ca.scale()(kRoll), ca.scale()(kPitch), 1e-15);
}

// What the allocator reports is what the clipped motors deliver: the achieved control is
// ControlFromMotors(motors()) and each torque axis is flagged by the sign of asked - achieved, so
// that the rate loop's anti-windup sees every loss, the final clip's included. Computing either
// from the command before the clip would hide the saturation from the rate loop.
TEST(ControlAllocationTest, AchievedTorqueAndFlagsComeFromTheClippedMotors) {
  ControlAllocation ca = MakeClover();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  int lost_to_clip = 0;
  for (int k = 0; k < 2000; ++k) {
    Eigen::Vector4d c;
    c << d(rng), d(rng), d(rng), d(rng);
    const Eigen::Vector4d u = ca.Allocate(c.head<3>(), c(kThrustZ));
    const Eigen::Vector4d achieved = ca.ControlFromMotors(u);
    // (Unsaturated, allocated() is the command itself: the mix's rounding apart.)
    ASSERT_LT((ca.allocated() - achieved).norm(), 1e-9) << k;
    const Eigen::Vector3d missing = c.head<3>() - achieved.head<3>();
    const bool achieved_all = missing.squaredNorm() < 1e-6;
    ASSERT_EQ(ca.torque_achieved(), achieved_all) << k;
    for (int j = 0; j < 3; ++j) {
      // Away from the flag's threshold, where rounding cannot decide it.
      if (achieved_all || std::fabs(missing(j)) < 1e-6) continue;
      ASSERT_EQ(ca.saturation_positive()[j], missing(j) > 0.0) << k << " axis " << j;
      ASSERT_EQ(ca.saturation_negative()[j], missing(j) < 0.0) << k << " axis " << j;
    }
    if (!achieved_all) ++lost_to_clip;
  }
  EXPECT_GT(lost_to_clip, 1000);  // most of these commands saturate
}

}  // namespace
}  // namespace airpilot::control
