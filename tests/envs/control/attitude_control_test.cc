#include "envs/control/attitude_control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "envs/control/control_math.h"

namespace airpilot::control {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Eigen::Quaterniond Rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

TEST(AttitudeControlTest, ZeroErrorGivesZeroRates) {
  const AttitudeControl ac(CascadeParams{});
  const Eigen::Quaterniond q = Rot(0.4, Eigen::Vector3d(1, 2, 3));
  EXPECT_LT(ac.Update(q, q).norm(), 1e-12);
  // -q is the same attitude.
  EXPECT_LT(ac.Update(q, Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z())).norm(), 1e-12);
}

TEST(AttitudeControlTest, RollAndPitchErrorsGiveProportionalRates) {
  const AttitudeControl ac(CascadeParams{});
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  Eigen::Vector3d r = ac.Update(level, Rot(0.1, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(r.x(), 2.0 * std::sin(0.05) * 6.5, 1e-12);  // positive roll: right wing down
  EXPECT_NEAR(r.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.z(), 0.0, 1e-12);
  r = ac.Update(level, Rot(-0.1, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(r.y(), -2.0 * std::sin(0.05) * 6.5, 1e-12);
}

TEST(AttitudeControlTest, YawGainIsCompensatedForTheWeight) {
  const AttitudeControl ac(CascadeParams{});
  const Eigen::Vector3d r =
      ac.Update(Eigen::Quaterniond::Identity(), Rot(0.2, Eigen::Vector3d::UnitZ()));
  // 2 sin(w * 0.2 / 2) * P / w, about P * 0.2 for small angles.
  EXPECT_NEAR(r.z(), 2.0 * std::sin(0.4 * 0.1) * 2.8 / 0.4, 1e-12);
  EXPECT_NEAR(r.z(), 2.8 * 0.2, 2e-3);
  EXPECT_NEAR(r.head<2>().norm(), 0.0, 1e-12);
}

TEST(AttitudeControlTest, YawWeightOneIsFullQuaternionControl) {
  CascadeParams p;
  p.MC_YAW_WEIGHT = 1.0;
  const AttitudeControl ac(p);
  const Eigen::Quaterniond q = Rot(0.3, Eigen::Vector3d(0.2, -1, 0.4));
  const Eigen::Quaterniond qd = Rot(0.8, Eigen::Vector3d(1, 0.5, 2));
  const Eigen::Quaterniond qe = Canonical(q.conjugate() * qd);
  const Eigen::Vector3d expected = (2.0 * qe.vec()).cwiseProduct(Eigen::Vector3d(6.5, 6.5, 2.8));
  EXPECT_TRUE(ac.Update(q, qd).isApprox(expected, 1e-9));
}

TEST(AttitudeControlTest, YawWeightZeroIgnoresPureYawError) {
  CascadeParams p;
  p.MC_YAW_WEIGHT = 0.0;
  const AttitudeControl ac(p);
  EXPECT_LT(ac.Update(Eigen::Quaterniond::Identity(), Rot(1.0, Eigen::Vector3d::UnitZ())).norm(),
            1e-12);
}

TEST(AttitudeControlTest, TiltIsServedBeforeYaw) {
  const AttitudeControl ac(CascadeParams{});
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d pure_roll = ac.Update(level, Rot(0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d both =
      ac.Update(level, Rot(1.5, Eigen::Vector3d::UnitZ()) * Rot(0.3, Eigen::Vector3d::UnitX()));
  // The large yaw error barely changes the tilt correction (only by the down-weighted yaw part).
  const double tilt_pure = pure_roll.head<2>().norm();
  const double tilt_both = both.head<2>().norm();
  EXPECT_NEAR(tilt_both, tilt_pure, 0.15 * tilt_pure);
  EXPECT_GT(both.z(), 0.0);
}

TEST(AttitudeControlTest, RatesAreLimitedPerAxis) {
  const AttitudeControl ac(CascadeParams{});
  const Eigen::Vector3d r =
      ac.Update(Eigen::Quaterniond::Identity(), Rot(1.5, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(r.x(), 220.0 * M_PI / 180.0, 1e-12);
  const Eigen::Vector3d y =
      ac.Update(Eigen::Quaterniond::Identity(), Rot(-3.0, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(y.z(), -200.0 * M_PI / 180.0, 1e-12);
}

TEST(AttitudeControlTest, YawRateFeedForwardIsRotatedIntoBody) {
  const AttitudeControl ac(CascadeParams{});
  const double roll = 0.5;
  const Eigen::Quaterniond q = Rot(roll, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d r = ac.Update(q, q, 0.4);
  EXPECT_NEAR(r.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.y(), 0.4 * std::sin(roll), 1e-12);
  EXPECT_NEAR(r.z(), 0.4 * std::cos(roll), 1e-12);
}

TEST(AttitudeControlTest, InvalidInputsGiveFiniteRates) {
  const AttitudeControl ac(CascadeParams{});
  const Eigen::Quaterniond bad(kNan, 0, 0, 0);
  const Eigen::Quaterniond zero(0, 0, 0, 0);
  const Eigen::Quaterniond q = Rot(0.2, Eigen::Vector3d::UnitY());
  EXPECT_EQ(ac.Update(bad, q), Eigen::Vector3d::Zero());
  EXPECT_EQ(ac.Update(zero, q), Eigen::Vector3d::Zero());
  EXPECT_LT(ac.Update(q, bad).norm(), 1e-12);  // setpoint missing: hold
  EXPECT_TRUE(ac.Update(q, q, kNan).allFinite());
  // Non-normalised quaternions are normalised.
  const Eigen::Quaterniond q2(2.0 * q.w(), 2.0 * q.x(), 2.0 * q.y(), 2.0 * q.z());
  EXPECT_LT(ac.Update(q2, q).norm(), 1e-12);
}

// PX4 v1.14 AttitudeControl::update as written there (world frame, acos/asin), rates before the
// yaw feed-forward and the limits: the yardstick for our body-frame form.
Eigen::Vector3d Px4AttitudeRates(const Eigen::Quaterniond& q, Eigen::Quaterniond qd, double yaw_w,
                                 const Eigen::Vector3d& gain) {
  const Eigen::Vector3d e_z = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = qd * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond qd_red = QuaternionFromTwoVectors(e_z, e_z_d);
  if (std::fabs(qd_red.x()) > 1.0 - 1e-5 || std::fabs(qd_red.y()) > 1.0 - 1e-5) {
    qd_red = qd;
  } else {
    qd_red = qd_red * q;
  }
  Eigen::Quaterniond q_mix = qd_red.conjugate() * qd;
  if (q_mix.w() < 0.0) q_mix.coeffs() *= -1.0;
  const double w = Constrain(q_mix.w(), -1.0, 1.0), z = Constrain(q_mix.z(), -1.0, 1.0);
  qd = qd_red *
       Eigen::Quaterniond(std::cos(yaw_w * std::acos(w)), 0.0, 0.0, std::sin(yaw_w * std::asin(z)));
  const Eigen::Quaterniond qe = q.conjugate() * qd;
  const double sign = qe.w() >= 0.0 ? 1.0 : -1.0;
  return (2.0 * sign * qe.vec())
      .cwiseProduct(Eigen::Vector3d(gain.x(), gain.y(), gain.z() / yaw_w));
}

TEST(AttitudeControlTest, AgreesWithPx4sWorldFrameFormOnRandomAttitudes) {
  // Tilts up to 170 deg apart and every yaw error, for three yaw weights; rate limits out of the
  // way so that the error itself is compared.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const auto random_rotation = [&] {
    return Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
  };
  for (const double yaw_weight : {0.4, 0.8, 1.0}) {
    CascadeParams p;
    p.MC_YAW_WEIGHT = yaw_weight;
    p.MC_ROLLRATE_MAX = p.MC_PITCHRATE_MAX = p.MC_YAWRATE_MAX = 1e6;
    const AttitudeControl ac(p);
    const Eigen::Vector3d gain(p.MC_ROLL_P, p.MC_PITCH_P, p.MC_YAW_P);
    int compared = 0;
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Quaterniond q = random_rotation();
      // Half the setpoints near the attitude (a flight), half anywhere.
      const Eigen::Quaterniond qd =
          i % 2
              ? random_rotation()
              : (q * Rot(0.3 * normal(rng), Eigen::Vector3d(normal(rng), normal(rng), normal(rng))))
                    .normalized();
      const double cos_axes = (q * Eigen::Vector3d::UnitZ()).dot(qd * Eigen::Vector3d::UnitZ());
      if (cos_axes < std::cos(170.0 * M_PI / 180.0)) continue;
      const Eigen::Vector3d expected = Px4AttitudeRates(q, qd, yaw_weight, gain);
      ASSERT_LT((ac.Update(q, qd) - expected).cwiseAbs().maxCoeff(), 1e-11)
          << "weight " << yaw_weight << " case " << i;
      ++compared;
    }
    EXPECT_GT(compared, 19000);
  }
}

TEST(AttitudeControlTest, NearlyOppositeThrustAxesFollowPx4sCornerCase) {
  // 179.9 deg apart about x: PX4 takes the full attitude error, which has no down-weighted yaw.
  const AttitudeControl ac(CascadeParams{});
  const Eigen::Quaterniond qd = Rot(M_PI - 1.7e-3, Eigen::Vector3d::UnitX());
  const Eigen::Quaterniond qe = Canonical(qd);
  EXPECT_NEAR(ac.Update(Eigen::Quaterniond::Identity(), qd).x(),
              Constrain(2.0 * qe.x() * 6.5, -220.0 * M_PI / 180.0, 220.0 * M_PI / 180.0), 1e-12);
  // Nearly opposite but about a diagonal axis: PX4's general form, limits still hold.
  const Eigen::Vector3d r =
      ac.Update(Eigen::Quaterniond::Identity(), Rot(M_PI - 1e-2, Eigen::Vector3d(1, 1, 0)));
  EXPECT_TRUE(r.allFinite());
}

TEST(AttitudeControlTest, UpsideDownCornerCaseIsFinite) {
  const AttitudeControl ac(CascadeParams{});
  const Eigen::Vector3d r =
      ac.Update(Eigen::Quaterniond::Identity(), Rot(M_PI, Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(r.allFinite());
  EXPECT_GT(r.norm(), 1.0);
}

}  // namespace
}  // namespace airpilot::control
