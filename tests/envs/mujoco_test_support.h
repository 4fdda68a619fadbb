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
inline std::string CloverFolder() { return SourcePath("models/airframes/clover4"); }

// The Clover's airframe as experiments/config/airframe_loader.h reads it from
// models/airframes/clover4/airframe.toml (the env's tests do not link the loader; the loader's
// test, tests/experiments/config/airframe_loader_test.cc, checks that the two agree). `folder`
// is where its files are (a copy, say).
inline Airframe CloverAirframe(const std::string& folder = CloverFolder()) {
  Airframe a;
  a.name = "clover4";
  a.folder = folder;
  a.toml_path = folder + "/airframe.toml";
  a.mjcf = "clover4.xml";
  a.scene = "scene.xml";
  a.names = {"clover4", "root",   "imu", {"rotor1", "rotor2", "rotor3", "rotor4"},
             "hover",   "onboard"};
  a.rotor.motor_constant = 8.54858e-06;
  a.rotor.moment_constant = 0.06;
  a.rotor.time_constant_up = 0.0125;
  a.rotor.time_constant_down = 0.025;
  a.rotor.max_rot_velocity = 1100.0;
  a.rotor.command_scale = 1000.0;
  a.rotor.command_offset = 100.0;
  a.rotor.axial_thrust_speed = 25.0;
  a.rotor_drag_coefficient = 1.75e-04;
  a.spin = {1, 1, -1, -1};
  a.body_drag = {0.027, 0.027, 0.064};
  a.mass_sets["clover-cad"] = {0.7, {0.0347563, 0.0458929, 0.0977}};
  a.px4 = {{"CA_ROTOR_KM", "0.05"}, {"MPC_THR_HOVER", "0.5"}};
  return a;
}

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
      std::make_shared<QuadrotorModel>(ScenePath(), CloverAirframe());
  return model;
}

// A config with the model path made absolute, so tests run from any directory.
inline EnvConfig TestConfig() {
  EnvConfig c;
  c.model.path = ScenePath();
  return c;
}

}  // namespace airpilot::testing
