#include "envs/quadrotor_model.h"

#include <gtest/gtest.h>

#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

using testing::DronePath;
using testing::MujocoTest;
using testing::ReadFile;
using testing::ScenePath;
using testing::SourcePath;
using testing::TestTempFolder;
using testing::WriteTemp;

class QuadrotorModelTest : public MujocoTest {};

// A copy of the drone MJCF with every `from` replaced by `to`, loaded from a temporary file;
// returns the ModelError's message, which must name the file.
std::string ThrowsFor(const std::string& from, const std::string& to) {
  std::string xml = ReadFile(DronePath());
  EXPECT_NE(xml.find(from), std::string::npos) << from;
  for (size_t at = xml.find(from); at != std::string::npos; at = xml.find(from, at + to.size())) {
    xml.replace(at, from.size(), to);
  }
  const std::string path = WriteTemp("clover4.xml", xml);
  Airframe airframe = testing::CloverAirframe();
  airframe.folder = std::filesystem::path(path).parent_path().string();
  airframe.scene = "none.xml";
  try {
    QuadrotorModel model(path, airframe);
  } catch (const ModelError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    return message;
  }
  ADD_FAILURE() << "no ModelError for " << from;
  return "";
}

TEST_F(QuadrotorModelTest, LoadsTheShippedSceneWithEveryNamedElement) {
  QuadrotorModel model(ScenePath(), testing::CloverAirframe());
  EXPECT_DOUBLE_EQ(model.physics_rate_hz(), 500.0);
  EXPECT_DOUBLE_EQ(model.mass(), 1.5);
  EXPECT_DOUBLE_EQ(model.rotor().motor_constant, 8.54858e-06);
  EXPECT_DOUBLE_EQ(model.rotor().moment_constant, 0.06);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(model.ids().actuator[i], 0);
    EXPECT_NEAR(model.geometry().position_frd[i].head<2>().norm(), 0.083 * std::sqrt(2.0), 1e-9);
  }
  // PX4 quad X: motor 1 front-right, 2 rear-left, 3 front-left, 4 rear-right (FRD).
  EXPECT_GT(model.geometry().position_frd[0].x(), 0);
  EXPECT_GT(model.geometry().position_frd[0].y(), 0);
  EXPECT_LT(model.geometry().position_frd[1].x(), 0);
  EXPECT_LT(model.geometry().position_frd[1].y(), 0);
  EXPECT_GT(model.geometry().position_frd[2].x(), 0);
  EXPECT_LT(model.geometry().position_frd[2].y(), 0);
  // The two rotors of one spin sit on a diagonal.
  EXPECT_EQ(model.geometry().spin[0], model.geometry().spin[1]);
  EXPECT_EQ(model.geometry().spin[2], model.geometry().spin[3]);
  EXPECT_EQ(model.geometry().spin[0], -model.geometry().spin[2]);
}

TEST_F(QuadrotorModelTest, MissingFileNamesIt) {
  try {
    QuadrotorModel model("/nonexistent/clover.xml", testing::CloverAirframe());
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/clover.xml"), std::string::npos);
  }
}

TEST_F(QuadrotorModelTest, MalformedXmlNamesTheFile) {
  const std::string message = ThrowsFor("<actuator>", "<actuator><oops");
  EXPECT_NE(message.find("cannot load MJCF"), std::string::npos) << message;
}

TEST_F(QuadrotorModelTest, MissingElementsAreNamed) {
  // Every sensor and actuator renamed along with the site: only the env's own check can object.
  EXPECT_NE(ThrowsFor("\"rotor3\"", "\"rotor_c\"").find("site named 'rotor3'"), std::string::npos);
  EXPECT_NE(ThrowsFor("\"imu\"", "\"marker\"").find("site named 'imu'"), std::string::npos);
  EXPECT_NE(
      ThrowsFor("<motor name=\"rotor2\"", "<motor name=\"prop2\"").find("actuator named 'rotor2'"),
      std::string::npos);
  EXPECT_NE(ThrowsFor("<gyro name=\"body_rates\"", "<gyro name=\"gyro\"")
                .find("sensor named 'body_rates'"),
            std::string::npos);
  EXPECT_NE(
      ThrowsFor("<camera name=\"onboard\"", "<camera name=\"cam\"").find("camera named 'onboard'"),
      std::string::npos);
  EXPECT_NE(ThrowsFor("<key name=\"hover\"", "<key name=\"rest\"").find("keyframe named 'hover'"),
            std::string::npos);
}

TEST_F(QuadrotorModelTest, YawGearThatContradictsTheSpinIsRejected) {
  const std::string message = ThrowsFor("site=\"rotor1\" gear=\"0 0 1 0 0 -0.06\"",
                                        "site=\"rotor1\" gear=\"0 0 1 0 0 0.06\"");
  EXPECT_NE(message.find("gear"), std::string::npos) << message;
}

// The airframe's moment constant (airframe.toml) against the MJCF's gears: the error names the
// MJCF, the actuator, and the key with its value.
TEST_F(QuadrotorModelTest, MomentConstantThatDisagreesWithTheMjcfNamesFileActuatorAndKey) {
  Airframe airframe = testing::CloverAirframe();
  airframe.rotor.moment_constant = 0.05;
  try {
    QuadrotorModel model(ScenePath(), airframe);
    FAIL();
  } catch (const ModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(airframe.MjcfPath()), std::string::npos) << m;
    EXPECT_NE(m.find("actuator 'rotor1'"), std::string::npos) << m;
    EXPECT_NE(m.find("airframe.toml [rotor] moment_constant = 0.05"), std::string::npos) << m;
  }
}

// A room includes "airframe.xml": MuJoCo's VFS gives it the airframe flown, here a copy of the
// Clover's folder with another mass, and the copy's other files (its own scene aside).
TEST_F(QuadrotorModelTest, ARoomTakesTheAirframeItIsGivenThroughTheVfs) {
  const QuadrotorModel shipped(SourcePath("models/scenes/empty_lab.xml"),
                               testing::CloverAirframe());
  EXPECT_DOUBLE_EQ(shipped.mass(), 1.5);
  const std::filesystem::path copy = TestTempFolder() / "heavy";
  std::filesystem::create_directories(copy);
  std::string drone = ReadFile(DronePath());
  drone.replace(drone.find("mass=\"1.5\""), 10, "mass=\"2.5\"");
  std::ofstream(copy / "heavy.xml") << drone;
  Airframe heavy = testing::CloverAirframe(copy.string());
  heavy.mjcf = "heavy.xml";
  const QuadrotorModel model(SourcePath("models/scenes/empty_lab.xml"), heavy);
  EXPECT_DOUBLE_EQ(model.mass(), 2.5);
  EXPECT_EQ(AirframeVfsFiles(heavy, SourcePath("models/scenes/empty_lab.xml")),
            std::vector<std::string>{});  // its MJCF is there as airframe.xml only
}

// The physics, not the file: extra thrust on one rotor lifts, rolls and pitches the body
// according to where the rotor sits, and yaws it against the rotor's spin.
TEST_F(QuadrotorModelTest, EachRotorLiftsTiltsAndYawsWithTheRightSign) {
  QuadrotorModel model(ScenePath(), testing::CloverAirframe());
  const mjModel* m = model.model();
  for (int i = 0; i < 4; ++i) {
    mjData* d = mj_makeData(m);
    mj_resetDataKeyframe(m, d, model.ids().hover_key);
    d->ctrl[model.ids().actuator[i]] += 1.0;
    mj_forward(m, d);
    const int v = model.ids().qvel_adr;
    const Eigen::Vector3d site(m->site_pos + 3 * model.ids().rotor_site[i]);  // FLU
    EXPECT_GT(d->qacc[v + 2], 0.0) << "rotor " << i + 1 << " must lift";
    EXPECT_EQ(d->qacc[v + 3] > 0, site.y() > 0) << "roll of rotor " << i + 1;
    EXPECT_EQ(d->qacc[v + 4] > 0, site.x() < 0) << "pitch of rotor " << i + 1;
    // Spin +1 = counter-clockwise from above: the body reacts clockwise, negative about z-up.
    const double yaw_acc = d->qacc[v + 5];
    EXPECT_EQ(yaw_acc<0, model.geometry().spin[i]> 0) << "yaw of rotor " << i + 1;
    mj_deleteData(d);
  }
}

TEST_F(QuadrotorModelTest, HoverKeyframeHolds) {
  QuadrotorModel model(ScenePath(), testing::CloverAirframe());
  mjData* d = mj_makeData(model.model());
  mj_resetDataKeyframe(model.model(), d, model.ids().hover_key);
  const Eigen::Vector3d start(d->qpos);
  for (int i = 0; i < 2500; ++i) mj_step(model.model(), d);  // 5 s
  EXPECT_LT((Eigen::Vector3d(d->qpos) - start).norm(), 1e-6);
  EXPECT_EQ(d->ncon, 0);
  mj_deleteData(d);
}

}  // namespace
}  // namespace airpilot
