#include "envs/control/acceleration_to_thrust.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "envs/control/control_math.h"

namespace airpilot::control {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

double TiltDeg(const Eigen::Vector3d& thrust) {
  return std::acos(-thrust.z() / thrust.norm()) * 180.0 / M_PI;
}

TEST(AccelerationToThrustTest, ZeroAccelerationGivesHoverThrustUp) {
  const AccelerationToThrust a2t(CascadeParams{});
  const Eigen::Vector3d t = a2t.Convert(Eigen::Vector3d::Zero());
  EXPECT_NEAR(t.x(), 0.0, 1e-15);
  EXPECT_NEAR(t.y(), 0.0, 1e-15);
  EXPECT_NEAR(t.z(), -0.5, 1e-15);
  EXPECT_EQ(a2t.Saturate(t), t);
  const Eigen::Quaterniond q = ThrustToAttitude(t, 0.0);
  EXPECT_NEAR(q.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

TEST(AccelerationToThrustTest, VerticalAccelerationScalesWithHoverThrust) {
  const AccelerationToThrust a2t(CascadeParams{});
  // Climb at 1 g (NED z negative): twice hover.
  EXPECT_NEAR(a2t.Convert(Eigen::Vector3d(0, 0, -kGravity)).z(), -1.0, 1e-12);
  EXPECT_NEAR(a2t.Convert(Eigen::Vector3d(0, 0, -0.5 * kGravity)).z(), -0.75, 1e-12);
}

TEST(AccelerationToThrustTest, MinimumThrustInFreeFall) {
  const AccelerationToThrust a2t(CascadeParams{});
  const Eigen::Vector3d t = a2t.Convert(Eigen::Vector3d(0, 0, 3.0 * kGravity));
  EXPECT_NEAR(t.norm(), 0.12, 1e-12);
  EXPECT_LT(t.z(), 0.0);  // still pointing up, so that it defines an attitude
}

TEST(AccelerationToThrustTest, TiltIsLimited) {
  const AccelerationToThrust a2t(CascadeParams{});
  const Eigen::Vector3d t = a2t.Convert(Eigen::Vector3d(100.0, 50.0, 0.0));
  EXPECT_NEAR(TiltDeg(t), 45.0, 1e-9);
  EXPECT_NEAR(t.y() / t.x(), 0.5, 1e-9);  // direction kept
  // Vertical component still gives hover (the collective is divided by cos(tilt)).
  EXPECT_NEAR(t.z(), -0.5, 1e-12);
  // A small horizontal acceleration tilts by atan(a / g).
  const Eigen::Vector3d s = a2t.Convert(Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_NEAR(TiltDeg(s), std::atan(1.0 / kGravity) * 180.0 / M_PI, 1e-9);
  EXPECT_GT(s.x(), 0.0);  // thrust leans the way of the acceleration
}

TEST(AccelerationToThrustTest, DecoupleFlagChoosesTiltReference) {
  CascadeParams p;
  const Eigen::Vector3d acc(2.0, 0.0, -3.0);
  const AccelerationToThrust decoupled(p);
  EXPECT_NEAR(TiltDeg(decoupled.Convert(acc)), std::atan(2.0 / kGravity) * 180 / M_PI, 1e-9);
  p.MPC_ACC_DECOUPLE = 0;
  // v1.14 has no such parameter: its law stays the decoupled one.
  EXPECT_NEAR(TiltDeg(AccelerationToThrust(p).Convert(acc)), std::atan(2.0 / kGravity) * 180 / M_PI,
              1e-9);
  p.px4_version = "main";
  const AccelerationToThrust coupled(p);
  EXPECT_NEAR(TiltDeg(coupled.Convert(acc)), std::atan(2.0 / (kGravity + 3.0)) * 180 / M_PI, 1e-9);
}

TEST(AccelerationToThrustTest, SaturationGivesVerticalPriorityWithMargin) {
  const AccelerationToThrust a2t(CascadeParams{});
  // Vertical asks for more than the maximum: it keeps all but the 0.3 margin.
  Eigen::Vector3d t = a2t.Saturate(Eigen::Vector3d(0.5, 0.0, -1.2));
  EXPECT_NEAR(t.z(), -std::sqrt(1.0 - 0.09), 1e-12);
  EXPECT_NEAR(t.x(), 0.3, 1e-12);
  EXPECT_NEAR(t.norm(), 1.0, 1e-12);
  // Small horizontal demand: the margin shrinks to it.
  t = a2t.Saturate(Eigen::Vector3d(0.1, 0.0, -1.2));
  EXPECT_NEAR(t.x(), 0.1, 1e-12);
  EXPECT_NEAR(t.norm(), 1.0, 1e-12);
  // Vertical within limits: horizontal gets what is left.
  t = a2t.Saturate(Eigen::Vector3d(0.0, 1.0, -0.5));
  EXPECT_NEAR(t.z(), -0.5, 1e-12);
  EXPECT_NEAR(t.y(), std::sqrt(0.75), 1e-12);
  // Inside the limit: unchanged.
  const Eigen::Vector3d inside(0.2, -0.1, -0.6);
  EXPECT_EQ(a2t.Saturate(inside), inside);
}

TEST(AccelerationToThrustTest, HoverThrustOverrideIsClampedAndIgnoresNan) {
  AccelerationToThrust a2t(CascadeParams{});
  EXPECT_EQ(a2t.SetHoverThrust(0.556), 0.556);
  EXPECT_NEAR(a2t.Convert(Eigen::Vector3d::Zero()).z(), -0.556, 1e-15);
  EXPECT_EQ(a2t.SetHoverThrust(kNan), 0.556);
  EXPECT_EQ(a2t.SetHoverThrust(0.0), 0.12);
  EXPECT_EQ(a2t.SetHoverThrust(3.0), 1.0);
}

TEST(AccelerationToThrustTest, ProducedAccelerationInvertsHoverScaling) {
  const AccelerationToThrust a2t(CascadeParams{});
  const Eigen::Vector3d t = a2t.Convert(Eigen::Vector3d(2.0, -1.0, 0.0));
  const Eigen::Vector2d a = a2t.ProducedAccelerationXY(t);
  EXPECT_NEAR(a.x(), 2.0, 1e-9);
  EXPECT_NEAR(a.y(), -1.0, 1e-9);
}

TEST(BodyzToAttitudeTest, AxesAndHeading) {
  const Eigen::Vector3d body_z = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const double yaw = 0.7;
  const Eigen::Quaterniond q = BodyzToAttitude(body_z, yaw);
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  EXPECT_TRUE((q * Eigen::Vector3d::UnitZ()).isApprox(body_z, 1e-12));
  // Body x lies in the vertical plane of the heading: its horizontal part points along yaw.
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x.y(), x.x()), yaw, 1e-12);
  // Level thrust gives exactly the yaw.
  EXPECT_NEAR(YawFromQuaternion(BodyzToAttitude(Eigen::Vector3d::UnitZ(), -2.0)), -2.0, 1e-12);
}

TEST(BodyzToAttitudeTest, DegenerateInputsGiveAValidAttitude) {
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kNan, 0, 1),
                                   Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d(0, 0, -1)}) {
    const Eigen::Quaterniond q = BodyzToAttitude(v, 0.3);
    EXPECT_TRUE(q.coeffs().allFinite());
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  }
  EXPECT_TRUE(BodyzToAttitude(Eigen::Vector3d::UnitZ(), kNan).coeffs().allFinite());
}

TEST(LimitTiltTest, ParallelAndOpposite) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(LimitTilt(up, up, 0.5, std::cos(0.5)).isApprox(up));
  const Eigen::Vector3d r = LimitTilt(-up, up, M_PI / 4, std::cos(M_PI / 4));
  EXPECT_NEAR(std::acos(r.dot(up)), M_PI / 4, 1e-12);
}

TEST(LimitTiltTest, InsideTheLimitIsUnchangedAndBeyondItLandsOnTheLimit) {
  // PX4's rotation to min(angle, limit), as written there, for tilts either side of 35 deg.
  const double limit = 35.0 * M_PI / 180.0;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (double deg = 0.5; deg < 180.0; deg += 0.5) {
    const double tilt = deg * M_PI / 180.0;
    const Eigen::Vector3d body = Eigen::Vector3d(std::sin(tilt) * std::cos(deg),
                                                 std::sin(tilt) * std::sin(deg), std::cos(tilt));
    const double angle = std::min(std::acos(body.dot(up)), limit);
    const Eigen::Vector3d px4 =
        std::cos(angle) * up + std::sin(angle) * (body - body.dot(up) * up).normalized();
    const Eigen::Vector3d ours = LimitTilt(body, up, limit, std::cos(limit));
    EXPECT_LT((ours - px4).cwiseAbs().maxCoeff(), 1e-14) << deg << " deg";
    if (tilt <= limit) {
      EXPECT_EQ(ours, body) << deg << " deg";
    }
  }
}

}  // namespace
}  // namespace airpilot::control
