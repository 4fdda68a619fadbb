#include "envs/frames.h"

#include <gtest/gtest.h>

namespace airpilot {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

TEST(FramesTest, WorldVectorsSwapAndFlip) {
  const Vector3d enu(1.0, 2.0, 3.0);  // 1 east, 2 north, 3 up
  EXPECT_EQ(frames::EnuToNed(enu), Vector3d(2.0, 1.0, -3.0));
  EXPECT_EQ(frames::NedToEnu(frames::EnuToNed(enu)), enu);
}

TEST(FramesTest, BodyVectorsFlipYAndZ) {
  const Vector3d flu(1.0, 2.0, 3.0);
  EXPECT_EQ(frames::FluToFrd(flu), Vector3d(1.0, -2.0, -3.0));
  EXPECT_EQ(frames::FrdToFlu(frames::FluToFrd(flu)), flu);
}

TEST(FramesTest, LevelDroneFacingEastHasNedYawOfNinetyDegrees) {
  // MuJoCo's identity attitude: nose (body x) east. In NED that is yaw +90 deg.
  const Quaterniond q = frames::EnuFluToNedFrd(Quaterniond::Identity());
  const Eigen::Matrix3d r = q.toRotationMatrix();
  EXPECT_TRUE((r * Vector3d::UnitX()).isApprox(Vector3d(0, 1, 0), 1e-12));  // forward = east
  EXPECT_TRUE((r * Vector3d::UnitZ()).isApprox(Vector3d(0, 0, 1), 1e-12));  // down = down
  EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), M_PI_2, 1e-12);
  EXPECT_NEAR(frames::EnuYawToNed(0.0), M_PI_2, 1e-15);
  EXPECT_NEAR(frames::NedYawToEnu(frames::EnuYawToNed(0.3)), 0.3, 1e-15);
}

TEST(FramesTest, AttitudeConversionAgreesWithVectorConversionForAnyRotation) {
  for (int k = 0; k < 20; ++k) {
    const Quaterniond q_enu = Quaterniond::UnitRandom();
    const Quaterniond q_ned = frames::EnuFluToNedFrd(q_enu);
    const Vector3d v_flu = Vector3d::Random();
    // Rotating a body vector then converting the world frame = converting first, then rotating.
    const Vector3d a = frames::EnuToNed(q_enu * v_flu);
    const Vector3d b = q_ned * frames::FluToFrd(v_flu);
    EXPECT_TRUE(a.isApprox(b, 1e-12));
    EXPECT_TRUE(frames::NedFrdToEnuFlu(q_ned).isApprox(q_enu, 1e-12) ||
                frames::NedFrdToEnuFlu(q_ned).coeffs().isApprox(-q_enu.coeffs(), 1e-12));
  }
}

}  // namespace
}  // namespace airpilot

namespace airpilot {
namespace {

// The closed form against the product of the two half turns it stands for.
TEST(FramesTest, ClosedFormEqualsTheProductOfTheFrameRotations) {
  const Eigen::Quaterniond ned_from_enu(0.0, M_SQRT1_2, M_SQRT1_2, 0.0);
  const Eigen::Quaterniond flu_from_frd(0.0, 1.0, 0.0, 0.0);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
    const Eigen::Matrix3d expected = (ned_from_enu * q * flu_from_frd).toRotationMatrix();
    EXPECT_TRUE(frames::EnuFluToNedFrd(q).toRotationMatrix().isApprox(expected, 1e-12));
    EXPECT_NEAR(frames::EnuFluToNedFrd(q).norm(), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace airpilot
