#include "envs/control/cascade_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace airpilot::control {
namespace {

bool HasError(const std::vector<ParamError>& errors, const std::string& key) {
  for (const ParamError& e : errors) {
    if (e.key == key) return true;
  }
  return false;
}

TEST(CascadeParamsTest, DefaultsAreValidAt500Hz) {
  const CascadeParams p;
  const auto errors = p.Validate(500.0);
  for (const auto& e : errors) ADD_FAILURE() << e.key << ": " << e.message;
}

TEST(CascadeParamsTest, DefaultsArePx4Values) {
  const CascadeParams p;
  EXPECT_EQ(p.MPC_XY_P, 0.95);
  EXPECT_EQ(p.MPC_XY_VEL_P_ACC, 1.8);
  EXPECT_EQ(p.MPC_Z_VEL_I_ACC, 2.0);
  EXPECT_EQ(p.MPC_TILTMAX_AIR, 45.0);
  EXPECT_EQ(p.MC_ROLL_P, 6.5);
  EXPECT_EQ(p.MC_YAW_WEIGHT, 0.4);
  EXPECT_EQ(p.MC_ROLLRATE_P, 0.15);
  EXPECT_EQ(p.MC_YAW_TQ_CUTOFF, 2.0);
}

TEST(CascadeParamsTest, DescribeListsEveryFieldOnceWithDocAndDefaultInRange) {
  CascadeParams p;
  ParamList list;
  p.Describe(list);
  // 3 rates + 5 position + 7 velocity + 8 thrust + 7 attitude + 18 rate + 2 cutoffs + 2 rotor.
  EXPECT_EQ(list.params().size(), 53u);
  std::set<std::string> names;
  for (const Param& param : list.params()) {
    EXPECT_TRUE(names.insert(param.name).second) << "duplicate " << param.name;
    EXPECT_FALSE(param.doc.empty()) << param.name;
    EXPECT_LE(param.lo, param.hi) << param.name;
    if (param.kind == ParamKind::kDouble) {
      const double v = *static_cast<double*>(param.ptr);
      EXPECT_GE(v, param.lo) << param.name;
      EXPECT_LE(v, param.hi) << param.name;
    }
    if (param.name.size() > 3 && param.name.substr(param.name.size() - 3) == "_hz") {
      EXPECT_EQ(param.unit, "Hz") << param.name;
    }
  }
  // The pointers point into p: writing through them changes p.
  for (const Param& param : list.params()) {
    if (param.name == "MPC_XY_P") *static_cast<double*>(param.ptr) = 1.25;
  }
  EXPECT_EQ(p.MPC_XY_P, 1.25);
  EXPECT_TRUE(names.count("MPC_USE_HTE"));
  EXPECT_TRUE(names.count("MPC_ACC_DECOUPLE"));
}

TEST(CascadeParamsTest, LoopRateMustDividePhysicsRate) {
  CascadeParams p;
  p.rate_loop_hz = 300.0;
  p.attitude_loop_hz = 300.0;
  const auto errors = p.Validate(500.0);
  EXPECT_TRUE(HasError(errors, "rate_loop_hz"));
  EXPECT_TRUE(HasError(errors, "attitude_loop_hz"));
  EXPECT_FALSE(HasError(errors, "position_loop_hz"));
  // 250 divides 500, and 100 still divides it.
  p.rate_loop_hz = p.attitude_loop_hz = 250.0;
  EXPECT_TRUE(p.Validate(500.0).empty());
}

TEST(CascadeParamsTest, LoopRateAbovePhysicsRateIsAnError) {
  CascadeParams p;
  p.rate_loop_hz = 1000.0;
  EXPECT_TRUE(HasError(p.Validate(500.0), "rate_loop_hz"));
}

TEST(CascadeParamsTest, LoopsMustBeOrderedOuterSlowerThanInner) {
  CascadeParams p;
  p.position_loop_hz = 500.0;
  p.attitude_loop_hz = 250.0;
  const auto errors = p.Validate(500.0);
  EXPECT_TRUE(HasError(errors, "position_loop_hz"));
  p.position_loop_hz = 100.0;
  p.rate_loop_hz = 100.0;
  EXPECT_TRUE(HasError(p.Validate(500.0), "attitude_loop_hz"));
}

TEST(CascadeParamsTest, ThrustOrdering) {
  CascadeParams p;
  p.MPC_THR_HOVER = 0.1;  // below MPC_THR_MIN 0.12
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_THR_HOVER"));
  p = CascadeParams{};
  p.MPC_THR_MAX = 0.4;  // below hover
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_THR_HOVER"));
  p = CascadeParams{};
  p.MPC_THR_MAX = 1.2;
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_THR_MAX"));
}

TEST(CascadeParamsTest, TiltMustBeInZeroTo90) {
  CascadeParams p;
  p.MPC_TILTMAX_AIR = 0.0;
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_TILTMAX_AIR"));
  p.MPC_TILTMAX_AIR = 95.0;
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_TILTMAX_AIR"));
  p.MPC_TILTMAX_AIR = 90.0;
  EXPECT_FALSE(HasError(p.Validate(500.0), "MPC_TILTMAX_AIR"));
}

TEST(CascadeParamsTest, CutoffsMustBePositiveAndBelowNyquistOfTheirLoop) {
  CascadeParams p;
  p.IMU_DGYRO_CUTOFF = 250.0;  // Nyquist of 500 Hz
  EXPECT_TRUE(HasError(p.Validate(500.0), "IMU_DGYRO_CUTOFF"));
  p = CascadeParams{};
  p.MPC_VELD_LP = 60.0;  // position loop 100 Hz: Nyquist 50
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_VELD_LP"));
  p = CascadeParams{};
  p.MC_YAW_TQ_CUTOFF = 0.0;
  EXPECT_TRUE(HasError(p.Validate(500.0), "MC_YAW_TQ_CUTOFF"));
}

TEST(CascadeParamsTest, NegativeOrNonFiniteGainsAreErrors) {
  CascadeParams p;
  p.MC_ROLLRATE_P = -0.1;
  p.MPC_Z_P = std::nan("");
  p.MC_YAW_P = INFINITY;
  const auto errors = p.Validate(500.0);
  EXPECT_TRUE(HasError(errors, "MC_ROLLRATE_P"));
  EXPECT_TRUE(HasError(errors, "MPC_Z_P"));
  EXPECT_TRUE(HasError(errors, "MC_YAW_P"));
  p = CascadeParams{};
  p.MPC_XY_VEL_P_ACC = 0.0;  // the anti-windup divides by it
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_XY_VEL_P_ACC"));
  p = CascadeParams{};
  p.MPC_ACC_DECOUPLE = 2;
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_ACC_DECOUPLE"));
}

TEST(CascadeParamsTest, Px4VersionDefaultsToV1_14AndGatesMainOnlyParameters) {
  CascadeParams p;
  EXPECT_EQ(p.px4_version, "1.14");
  EXPECT_EQ(p.Px4VersionKind(), Px4Version::kV1_14);
  p.MPC_ACC_DECOUPLE = 0;  // exists only in PX4 main
  EXPECT_TRUE(HasError(p.Validate(500.0), "MPC_ACC_DECOUPLE"));
  p.px4_version = "main";
  EXPECT_EQ(p.Px4VersionKind(), Px4Version::kMain);
  EXPECT_FALSE(HasError(p.Validate(500.0), "MPC_ACC_DECOUPLE"));
  p.px4_version = "1.12";
  EXPECT_TRUE(HasError(p.Validate(500.0), "px4_version"));
}

TEST(CascadeParamsTest, BadPhysicsRate) {
  const CascadeParams p;
  EXPECT_TRUE(HasError(p.Validate(0.0), "physics_rate_hz"));
  EXPECT_TRUE(HasError(p.Validate(std::nan("")), "physics_rate_hz"));
  // 500 Hz loops cannot run on a 400 Hz physics step.
  EXPECT_TRUE(HasError(p.Validate(400.0), "rate_loop_hz"));
}

TEST(CascadeParamsTest, ValidAt1000HzWithRateLoopsAt500) {
  const CascadeParams p;
  EXPECT_TRUE(p.Validate(1000.0).empty());
}

}  // namespace
}  // namespace airpilot::control
