// Test support for MuJoCo-backed tests: a fixture that fails the test on any MuJoCo warning, and
// helpers to load the shipped model and variants of it written to temporary files.
#pragma once

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "envs/drone_env.h"
#include "envs/quadrotor_model.h"
#include "tests/support/temp_dir.h"

namespace airpilot::testing {

inline std::string SourcePath(const std::string& relative) {
  return std::string(AIRPILOT_SOURCE_DIR) + "/" + relative;
}
inline std::string ScenePath() { return SourcePath("models/airframes/clover4/scene.xml"); }
inline std::string DronePath() { return SourcePath("models/airframes/clover4/clover4.xml"); }

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes text to a fresh file in the test's temporary folder (removed when the test ends) and
// returns its path.
inline std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path p = TestTempFolder() / name;
  std::ofstream(p) << text;
  return p.string();
}

// MuJoCo reports warnings through a global callback: tests (never the library) install one that
// records them, and the fixture fails any test during which one was raised.
class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Warnings().clear();
    mju_user_warning = [](const char* msg) { Warnings() += std::string(msg) + "\n"; };
  }
  void TearDown() override {
    mju_user_warning = nullptr;
    EXPECT_TRUE(Warnings().empty()) << "MuJoCo warned: " << Warnings();
  }
  static std::string& Warnings() {
    static std::string warnings;
    return warnings;
  }
};

inline std::shared_ptr<const QuadrotorModel> SharedScene() {
  static std::shared_ptr<const QuadrotorModel> model =
      std::make_shared<QuadrotorModel>(ScenePath());
  return model;
}

// A config with the model path made absolute, so tests run from any directory.
inline EnvConfig TestConfig() {
  EnvConfig c;
  c.model.path = ScenePath();
  return c;
}

}  // namespace airpilot::testing
