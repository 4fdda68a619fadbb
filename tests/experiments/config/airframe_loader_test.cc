#include "experiments/config/airframe_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "envs/quadrotor_model.h"
#include "experiments/config/config_error.h"
#include "experiments/config/env_setup.h"
#include "tests/envs/mujoco_test_support.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;
using testing::CloverFolder;
using testing::ReadFile;

// The shipped clover4 folder copied into the test's folder, its airframe.toml's first match of
// `from` (a regex) replaced by `to`.
fs::path CopyWith(const std::string& from, const std::string& to) {
  const fs::path copy = testing::TestTempFolder() / "mine";
  fs::remove_all(copy);
  fs::copy(CloverFolder(), copy, fs::copy_options::recursive);
  const std::string text = ReadFile((copy / "airframe.toml").string());
  const std::string edited =
      std::regex_replace(text, std::regex(from), to, std::regex_constants::format_first_only);
  EXPECT_NE(text, edited) << from;
  std::ofstream(copy / "airframe.toml") << edited;
  return copy;
}

std::string LoadError(const fs::path& folder) {
  try {
    LoadAirframe(folder.string());
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError";
  return "";
}

TEST(AirframeLoaderTest, ReadsTheClover4FolderAsTheEnvTestsSupportHasIt) {
  const Airframe a = LoadAirframe(CloverFolder());
  const Airframe b = testing::CloverAirframe();
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.mjcf, b.mjcf);
  EXPECT_EQ(a.scene, b.scene);
  EXPECT_EQ(a.names.body, b.names.body);
  EXPECT_EQ(a.names.root_joint, b.names.root_joint);
  EXPECT_EQ(a.names.imu_site, b.names.imu_site);
  EXPECT_EQ(a.names.rotors, b.names.rotors);
  EXPECT_EQ(a.names.hover_key, b.names.hover_key);
  EXPECT_EQ(a.names.camera, b.names.camera);
  // Bit for bit: the numbers the env flew when they were <custom> numerics of the MJCF.
  EXPECT_EQ(a.rotor.motor_constant, b.rotor.motor_constant);
  EXPECT_EQ(a.rotor.moment_constant, b.rotor.moment_constant);
  EXPECT_EQ(a.rotor.time_constant_up, b.rotor.time_constant_up);
  EXPECT_EQ(a.rotor.time_constant_down, b.rotor.time_constant_down);
  EXPECT_EQ(a.rotor.max_rot_velocity, b.rotor.max_rot_velocity);
  EXPECT_EQ(a.rotor.command_scale, b.rotor.command_scale);
  EXPECT_EQ(a.rotor.command_offset, b.rotor.command_offset);
  EXPECT_EQ(a.rotor.axial_thrust_speed, b.rotor.axial_thrust_speed);
  EXPECT_EQ(a.rotor_drag_coefficient, b.rotor_drag_coefficient);
  EXPECT_EQ(a.spin, b.spin);
  EXPECT_EQ(a.body_drag, b.body_drag);
  ASSERT_EQ(a.mass_sets.size(), 1u);
  EXPECT_EQ(a.mass_sets.at("clover-cad").mass, 0.7);
  EXPECT_EQ(a.mass_sets.at("clover-cad").inertia, b.mass_sets.at("clover-cad").inertia);
  EXPECT_EQ(a.px4, b.px4);
}

TEST(AirframeLoaderTest, AnUnknownAirframeListsTheKnownOnes) {
  ModelParams m;
  m.airframe = "x9000";
  try {
    FindAirframeFolder(m);
    FAIL();
  } catch (const ModelError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("unknown airframe 'x9000'"), std::string::npos) << message;
    EXPECT_NE(message.find("known airframes: "), std::string::npos) << message;
    EXPECT_NE(message.find("clover4"), std::string::npos) << message;
  }
  m.airframe = "../airframes/clover4";  // a name, not a path
  EXPECT_THROW(FindAirframeFolder(m), ModelError);
  m.airframe = "clover4";
  EXPECT_EQ(fs::path(FindAirframeFolder(m)).filename(), "clover4");
}

TEST(AirframeLoaderTest, AMissingOrBadKeyNamesTheFileAndTheKey) {
  const std::string toml = "airframe.toml: ";
  std::string m = LoadError(CopyWith("motor_constant = [^\n]*\n", ""));
  EXPECT_NE(m.find(toml + "[rotor] motor_constant: missing"), std::string::npos) << m;
  m = LoadError(CopyWith("axial_thrust_speed = 25.0", "axial_thrust_speed = -1"));
  EXPECT_NE(m.find(toml + "[rotor] axial_thrust_speed: -1 must be > 0"), std::string::npos) << m;
  m = LoadError(CopyWith("spin = \\[1, 1", "spin = [1, 2"));
  EXPECT_NE(m.find(toml + "[rotor] spin: values must be 1 or -1"), std::string::npos) << m;
  m = LoadError(CopyWith("camera = \"onboard\"", "camera = \"onboard\"\ncolour = \"red\""));
  EXPECT_NE(m.find(toml + "[names] colour: unknown key"), std::string::npos) << m;
  m = LoadError(CopyWith("MPC_THR_HOVER = 0.5", "MPC_THR_HOVERING = 0.5"));
  EXPECT_NE(m.find(toml + "[px4] MPC_THR_HOVERING: unknown"), std::string::npos) << m;
  m = LoadError(CopyWith("mass = 0.7", "mass = \"heavy\""));
  EXPECT_NE(m.find(toml + "[mass_sets.clover-cad] mass: must be a number"), std::string::npos) << m;
}

TEST(AirframeLoaderTest, AFolderWithoutItsMjcfNamesTheFileAndTheKey) {
  const fs::path copy = CopyWith("mjcf = \"clover4.xml\"", "mjcf = \"clover4.xml\" ");
  fs::remove(copy / "clover4.xml");
  const std::string m = LoadError(copy);
  EXPECT_NE(m.find((copy / "airframe.toml").string() + ": mjcf: \"clover4.xml\": no such file"),
            std::string::npos)
      << m;
  fs::remove(copy / "airframe.toml");
  EXPECT_NE(LoadError(copy).find("airframe.toml: no such file"), std::string::npos);
}

// A folder of one's own through model.airframe_dir, its [px4] the cascade's defaults unless a
// [cascade] key says otherwise; a mass set the airframe lacks is refused naming its sets.
TEST(AirframeLoaderTest, AirframeDirPx4DefaultsAndCascadeOverrides) {
  const fs::path copy =
      CopyWith("MPC_THR_HOVER = 0.5", "MPC_THR_HOVER = 0.61\nMC_ROLLRATE_P = 0.14");
  EnvConfig c = LoadEnvConfig("", {"model.airframe_dir=" + copy.string()});
  EXPECT_EQ(c.cascade.MPC_THR_HOVER, 0.61);
  EXPECT_EQ(c.cascade.MC_ROLLRATE_P, 0.14);
  c = LoadEnvConfig("", {"model.airframe_dir=" + copy.string(), "cascade.MPC_THR_HOVER=0.7"});
  EXPECT_EQ(c.cascade.MPC_THR_HOVER, 0.7);
  EXPECT_EQ(c.cascade.MC_ROLLRATE_P, 0.14);
  EXPECT_EQ(LoadEnvConfig("", {}).cascade.MC_ROLLRATE_P, 0.15);  // the Clover sets none
  try {
    LoadEnvConfig("", {"model.mass_set=payload"});
    FAIL();
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("model.mass_set: 'payload' is no mass set of "), std::string::npos) << m;
    EXPECT_NE(m.find("(its sets: file, clover-cad)"), std::string::npos) << m;
  }
  // A [px4] value out of its [cascade] key's range is blamed on the airframe.toml key.
  const fs::path bad = CopyWith("MPC_THR_HOVER = 0.5", "MPC_THR_HOVER = 7");
  try {
    LoadEnvConfig("", {"model.airframe_dir=" + bad.string()});
    FAIL();
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("airframe.toml [px4] MPC_THR_HOVER: cascade.MPC_THR_HOVER"), std::string::npos)
        << m;
  }
}

}  // namespace
}  // namespace airpilot
