#include "envs/control/rate_control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace airpilot::control {
namespace {

constexpr double kHz = 500.0;
constexpr double kDt = 1.0 / kHz;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

// The first-order filter's coefficient at the rate loop's period.
double Alpha(double cutoff_hz) { return kDt / (kDt + 1.0 / (2.0 * M_PI * cutoff_hz)); }

CascadeParams Main() {
  CascadeParams p;
  p.px4_version = "main";
  return p;
}

TEST(RateControlTest, ZeroInputGivesZeroTorque) {
  RateControl rc(CascadeParams{});
  for (int i = 0; i < 10; ++i) EXPECT_EQ(rc.Update(kZero, kZero, kDt), kZero);
  EXPECT_EQ(rc.integral(), kZero);
}

TEST(RateControlTest, ProportionalOnFirstCall) {
  RateControl rc(CascadeParams{});
  const Eigen::Vector3d t = rc.Update(kZero, Eigen::Vector3d(1.0, -2.0, 1.0), kDt);
  EXPECT_NEAR(t.x(), 0.15, 1e-12);
  EXPECT_NEAR(t.y(), -0.30, 1e-12);
  // v1.14 has no yaw-torque filter: yaw is P alone too.
  EXPECT_NEAR(t.z(), 0.2, 1e-12);
  // PX4 main passes yaw through its torque low-pass, starting from zero.
  RateControl main(Main());
  EXPECT_NEAR(main.Update(kZero, Eigen::Vector3d(1.0, -2.0, 1.0), kDt).z(), Alpha(2.0) * 0.2,
              1e-12);
}

TEST(RateControlTest, GainKScalesPidButNotFeedForward) {
  CascadeParams p;
  p.MC_ROLLRATE_K = 2.0;
  p.MC_ROLLRATE_FF = 0.1;
  RateControl rc(p);
  // Rate equals setpoint: only feed-forward acts.
  EXPECT_NEAR(rc.Update(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0), kDt).x(), 0.1, 1e-12);
  RateControl rc2(p);
  EXPECT_NEAR(rc2.Update(kZero, Eigen::Vector3d(1, 0, 0), kDt).x(), 2.0 * 0.15 + 0.1, 1e-12);
}

TEST(RateControlTest, DerivativeOnFilteredAngularAcceleration) {
  RateControl rc(CascadeParams{});
  // Roll rate ramping at 10 rad/s^2, setpoint following: only D (and a little I) acts.
  Eigen::Vector3d t;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d rate(10.0 * i * kDt, 0.0, 0.0);
    t = rc.Update(rate, rate, kDt);
  }
  EXPECT_NEAR(rc.angular_acceleration().x(), 10.0, 1e-6);
  EXPECT_NEAR(t.x(), -0.003 * 10.0, 1e-6);
  // A one-sample spike is smoothed: the filtered response is a fraction of the raw derivative.
  RateControl spike(CascadeParams{});
  spike.Update(kZero, kZero, kDt);
  spike.Update(Eigen::Vector3d(1.0, 0, 0), Eigen::Vector3d(1.0, 0, 0), kDt);
  EXPECT_NEAR(spike.angular_acceleration().x(), Alpha(30.0) * 1.0 / kDt, 1e-9);
  EXPECT_LT(spike.angular_acceleration().x(), 0.3 * 1.0 / kDt);
}

TEST(RateControlTest, IntegratorAccumulatesAndIsClamped) {
  RateControl rc(CascadeParams{});
  const Eigen::Vector3d sp(0.1, -0.1, 0.1);
  for (int i = 0; i < 500; ++i) rc.Update(kZero, sp, kDt);  // 1 s
  const double f = 1.0 - std::pow(0.1 / (400.0 * M_PI / 180.0), 2);
  EXPECT_NEAR(rc.integral().x(), f * 0.2 * 0.1 * 1.0, 1e-9);
  EXPECT_NEAR(rc.integral().y(), -f * 0.2 * 0.1 * 1.0, 1e-9);
  EXPECT_NEAR(rc.integral().z(), f * 0.1 * 0.1 * 1.0, 1e-9);
  // Long constant error: clamped to the INT_LIM.
  for (int i = 0; i < 50000; ++i) rc.Update(kZero, Eigen::Vector3d(2.0, -2.0, 2.0), kDt);
  EXPECT_NEAR(rc.integral().x(), 0.3, 1e-12);
  EXPECT_NEAR(rc.integral().y(), -0.3, 1e-12);
  EXPECT_NEAR(rc.integral().z(), 0.3, 1e-12);
}

TEST(RateControlTest, IntegratorFactorFadesWithLargeErrors) {
  RateControl rc(CascadeParams{});
  const double e400 = 400.0 * M_PI / 180.0;
  rc.Update(kZero, Eigen::Vector3d(e400, 0.5 * e400, 0.0), kDt);
  EXPECT_NEAR(rc.integral().x(), 0.0, 1e-15);  // factor 0 at 400 deg/s
  EXPECT_NEAR(rc.integral().y(), 0.75 * 0.2 * 0.5 * e400 * kDt, 1e-12);
  rc.Reset();
  rc.Update(kZero, Eigen::Vector3d(2.0 * e400, 0.0, 0.0), kDt);
  EXPECT_EQ(rc.integral().x(), 0.0);  // factor clamped at 0, never negative
}

TEST(RateControlTest, SaturationBlocksIntegratorInThatDirectionOnly) {
  RateControl rc(CascadeParams{});
  rc.SetSaturation({true, false, false}, {false, true, false});
  for (int i = 0; i < 100; ++i) rc.Update(kZero, Eigen::Vector3d(0.5, -0.5, 0.5), kDt);
  EXPECT_EQ(rc.integral().x(), 0.0);  // positive roll blocked
  EXPECT_EQ(rc.integral().y(), 0.0);  // negative pitch blocked
  EXPECT_GT(rc.integral().z(), 0.0);  // yaw free
  // The other direction still integrates (unwinds).
  for (int i = 0; i < 100; ++i) rc.Update(kZero, Eigen::Vector3d(-0.5, 0.5, 0.0), kDt);
  EXPECT_LT(rc.integral().x(), 0.0);
  EXPECT_GT(rc.integral().y(), 0.0);
}

// PX4 v1.13+ (vehicle_angular_velocity): the D term's angular acceleration passes a first-order
// AlphaFilter, y += a (x - y), a = dt / (dt + 1 / (2 pi IMU_DGYRO_CUTOFF)). A step in the angular
// acceleration (a rate ramp starting at k = 1) must give exactly 1 - (1 - a)^k of the step: the
// first-order law, which a second-order filter (v1.12's LowPassFilter2p) would miss at every k.
TEST(RateControlTest, DerivativeFilterHasAFirstOrderStepResponse) {
  for (const CascadeParams& p : {CascadeParams{}, Main()}) {
    RateControl rc(p);
    const double a = Alpha(p.IMU_DGYRO_CUTOFF);
    const double step = 10.0;  // rad/s^2
    rc.Update(kZero, kZero, kDt);
    for (int k = 1; k <= 40; ++k) {
      const Eigen::Vector3d rate(step * k * kDt, 0.0, 0.0);
      rc.Update(rate, rate, kDt);
      EXPECT_NEAR(rc.angular_acceleration().x(), step * (1.0 - std::pow(1.0 - a, k)), 1e-9)
          << "sample " << k;
    }
  }
}

TEST(RateControlTest, YawTorqueIsLowPassedOnlyInPx4Main) {
  RateControl rc(Main());
  const Eigen::Vector3d sp(0, 0, 1.0);
  const double a = Alpha(2.0);
  double expected = 0.0;
  for (int i = 0; i < 5; ++i) {
    const double raw = 0.2 * 1.0 + rc.integral().z();
    expected += a * (raw - expected);
    EXPECT_NEAR(rc.Update(kZero, sp, kDt).z(), expected, 1e-12);
  }
  RateControl v1_14(CascadeParams{});
  for (int i = 0; i < 5; ++i) {
    const double raw = 0.2 * 1.0 + v1_14.integral().z();
    EXPECT_NEAR(v1_14.Update(kZero, sp, kDt).z(), raw, 1e-12);
  }
}

TEST(RateControlTest, NonFiniteInputsGiveFiniteTorque) {
  RateControl rc(CascadeParams{});
  rc.Update(Eigen::Vector3d(0.1, 0.2, 0.3), kZero, kDt);
  const Eigen::Vector3d bad(kNan, kInf, -kInf);
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(rc.Update(bad, kZero, kDt).allFinite());
    EXPECT_TRUE(rc.Update(kZero, bad, kDt).allFinite());
    EXPECT_TRUE(rc.Update(bad, bad, kNan).allFinite());
  }
  EXPECT_TRUE(rc.integral().allFinite());
  EXPECT_TRUE(rc.angular_acceleration().allFinite());
  EXPECT_TRUE(rc.Update(kZero, Eigen::Vector3d(1, 1, 1), kDt).allFinite());
}

TEST(RateControlTest, ResetClearsState) {
  RateControl rc(CascadeParams{});
  for (int i = 0; i < 100; ++i)
    rc.Update(Eigen::Vector3d(i * 0.01, 0, 0), Eigen::Vector3d(1, 1, 1), kDt);
  rc.SetSaturation({true, true, true}, {true, true, true});
  rc.Reset();
  EXPECT_EQ(rc.integral(), kZero);
  EXPECT_EQ(rc.angular_acceleration(), kZero);
  // Saturation flags are cleared too: the integrator grows again.
  rc.Update(kZero, Eigen::Vector3d(1, 1, 1), kDt);
  EXPECT_GT(rc.integral().x(), 0.0);
}

}  // namespace
}  // namespace airpilot::control
