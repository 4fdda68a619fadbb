#include "envs/mujoco_errors.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <string>

#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

// A ball dropped on a plane with a stack too small for its contact: mj_step's collision stage
// overflows MuJoCo's stack ("Stack overflow", mju_error deep inside the engine's C code) once
// the ball lands, after compiling and the first steps went well.
constexpr char kSmallStack[] = R"(<mujoco>
  <size nstack="120"/>
  <worldbody>
    <geom type="plane" size="5 5 .1"/>
    <body pos="0 0 0.3"><freejoint/><geom size="0.1"/></body>
  </worldbody>
</mujoco>)";

class MuJoCoErrorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mju_user_error = ThrowMuJoCoError;
    mju_user_warning = PrintMuJoCoWarning;
  }
  void TearDown() override {
    mju_user_error = nullptr;
    mju_user_warning = nullptr;
  }
};

TEST_F(MuJoCoErrorsTest, AnEngineErrorIsThrownThroughMjStepAndLogsNothing) {
  const std::string path = testing::WriteTemp("small_stack.xml", kSmallStack);
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  int steps = 0;
  try {
    for (; steps < 2000; ++steps) mj_step(m, d);
    ADD_FAILURE() << "no MuJoCo error in 2000 steps";
  } catch (const MuJoCoError& e) {
    EXPECT_EQ(std::string(e.what()), "MuJoCo error: Stack overflow");
  }
  EXPECT_GT(steps, 10);  // thrown from a step deep in the flight, not from the first
  mj_deleteData(d);
  mj_deleteModel(m);
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));  // MuJoCo's default handler's file
}

TEST_F(MuJoCoErrorsTest, AllocationFailuresAndWarningsTakeTheHandlers) {
  // Out of memory: MuJoCo's allocator is refused (here by a hook that refuses everything) while
  // making an mjData, and calls mju_error.
  const std::string path = testing::WriteTemp("small_stack.xml", kSmallStack);
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  mju_user_malloc = [](size_t) -> void* { return nullptr; };
  try {
    mj_makeData(m);
    ADD_FAILURE() << "an mjData made without memory";
  } catch (const MuJoCoError& e) {
    EXPECT_NE(std::string(e.what()).find("allocate"), std::string::npos) << e.what();
  }
  mju_user_malloc = nullptr;
  mj_deleteModel(m);
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  mju_warning("a test warning");
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "MuJoCo warning: a test warning\n");
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

}  // namespace
}  // namespace airpilot
