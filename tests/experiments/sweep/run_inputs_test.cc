// Run inputs: the files a run reads besides its config, found as MuJoCo finds them, hashed into
// the run id and the training store's key.
#include "experiments/sweep/run_inputs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiments/config/config_error.h"
#include "experiments/sweep/training_store.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

class RunInputsTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = temp_.path() / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  airpilot::testing::TempDir temp_{"run_inputs_test"};
};

std::vector<std::string> Names(const RunInputs& inputs) {
  std::vector<std::string> names;
  for (const RunInput& f : inputs.files) names.push_back(f.name);
  return names;
}

TEST_F(RunInputsTest, TheShippedSceneIsItsFileAndTheDroneItIncludes) {
  const std::string clover = "models/airframes/clover4/";
  const RunInputs inputs = ReadRunInputs(clover + "scene.xml");
  EXPECT_EQ(Names(inputs), (std::vector<std::string>{clover + "scene.xml", clover + "clover4.xml",
                                                     clover + "airframe.toml"}));
  // Names as the config gives them (machine independent), paths where they were read.
  EXPECT_TRUE(fs::exists(inputs.files[1].path));
  EXPECT_EQ(inputs.Text(), inputs.files[0].hash + " " + clover + "scene.xml\n" +
                               inputs.files[1].hash + " " + clover + "clover4.xml\n" +
                               inputs.files[2].hash + " " + clover + "airframe.toml\n");
  // The default (model.path = ""): the airframe's own scene, the same files.
  EXPECT_EQ(ReadRunInputs(ModelParams()).Text(), inputs.Text());
  // A room's "airframe.xml" is the airframe's MJCF, as MuJoCo's VFS gives it.
  const RunInputs rooms = ReadRunInputs("models/scenes/forest.xml");
  EXPECT_EQ(Names(rooms),
            (std::vector<std::string>{"models/scenes/forest.xml", "models/scenes/room_common.xml",
                                      clover + "clover4.xml", clover + "airframe.toml"}));
}

// An airframe of one's own (model.airframe_dir): its files under the name the config gives the
// folder, its mesh found through the VFS before a file of the same name beside the scene.
TEST_F(RunInputsTest, AnAirframeDirIsNamedAsTheConfigNamesIt) {
  const fs::path mine = temp_.path() / "mine";
  fs::copy(fs::path(AIRPILOT_SOURCE_DIR) / "models/airframes/clover4", mine,
           fs::copy_options::recursive);
  Write("mine/frame.stl", "solid");
  Write("room/frame.stl", "another");
  const std::string room = Write("room/room.xml", R"(<mujoco><include file="airframe.xml"/>
<asset><mesh name="m" file="frame.stl"/></asset></mujoco>)");
  ModelParams m;
  m.airframe_dir = mine.string();
  m.path = room;
  const RunInputs inputs = ReadRunInputs(m);
  const std::string dir = mine.lexically_normal().string();
  EXPECT_EQ(Names(inputs), (std::vector<std::string>{room, dir + "/clover4.xml", dir + "/frame.stl",
                                                     dir + "/airframe.toml"}));
  // Editing the airframe's constants changes the inputs, so the run ids.
  const std::string before = inputs.Text();
  std::ofstream(mine / "airframe.toml", std::ios::app) << "\n# edited\n";
  EXPECT_NE(ReadRunInputs(m).Text(), before);
}

// Includes at any depth and asset files resolve against the main file's folder (meshdir and
// texturedir inside it), as MuJoCo 2.2 resolves them; a commented-out include is no input.
TEST_F(RunInputsTest, NestedIncludesAndAssetsResolveAsMujocoResolvesThem) {
  const std::string main = Write("m/main.xml", R"(<mujoco>
  <compiler meshdir="meshes" texturedir='textures'/>
  <!-- <include file="gone.xml"/> -->
  <include file="sub/a.xml"/>
  <asset>
    <mesh name="frame" file="frame.stl"/>
    <texture name="sky" type="skybox" fileup="up.png" filedown="down.png"/>
  </asset>
</mujoco>)");
  Write("m/sub/a.xml", R"(<mujoco><include file="b.xml"/></mujoco>)");
  Write("m/b.xml", "<mujoco/>");      // where MuJoCo 2.2 looks for a.xml's b.xml
  Write("m/sub/b.xml", "<mujoco/>");  // not here
  Write("m/meshes/frame.stl", "solid");
  Write("m/textures/up.png", "up");
  Write("m/textures/down.png", "down");
  const std::string name = (temp_.path() / "m/main.xml").string();
  const RunInputs inputs = ReadRunInputs(main);
  const std::string dir = (temp_.path() / "m").string();
  EXPECT_EQ(Names(inputs), (std::vector<std::string>{
                               name, dir + "/sub/a.xml", dir + "/b.xml", dir + "/meshes/frame.stl",
                               dir + "/textures/down.png", dir + "/textures/up.png",
                               "models/airframes/clover4/airframe.toml"}));
  const std::string before = RunId("[run]\n", inputs);
  const std::string key_before = TrainingKeyId("[ppo]\n", inputs.Text());
  Write("m/textures/up.png", "up, edited");  // one byte of one asset
  const RunInputs edited = ReadRunInputs(main);
  EXPECT_NE(RunId("[run]\n", edited), before);
  EXPECT_NE(TrainingKeyId("[ppo]\n", edited.Text()), key_before);
  EXPECT_EQ(RunId("[run]\n", ReadRunInputs(main)), RunId("[run]\n", edited));  // stable
  EXPECT_EQ(ParseInputsText(edited.Text()).size(), 7u);
  EXPECT_EQ(ParseInputsText(edited.Text())[1],
            std::make_pair(dir + "/sub/a.xml", edited.files[1].hash));
}

TEST_F(RunInputsTest, AFileThatCannotBeReadIsBadInputNamingIt) {
  const std::string main = Write("main.xml", R"(<mujoco><include file="missing.xml"/></mujoco>)");
  try {
    ReadRunInputs(main);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.xml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model.path"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace airpilot
