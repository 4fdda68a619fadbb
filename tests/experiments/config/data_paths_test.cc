// Where a relative path resolves: the config file's folder, then the working folder, then the data
// folder beside the binary; the loader tells a path key which folder set it.
#include "experiments/config/data_paths.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "experiments/config/config_error.h"
#include "experiments/config/env_setup.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

class DataPathsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(work_);
    fs::create_directories(config_);
    fs::current_path(work_);
  }
  void TearDown() override { fs::current_path(saved_cwd_); }
  static void Touch(const fs::path& p) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << "x";
  }

  const fs::path saved_cwd_ = fs::current_path();
  airpilot::testing::TempDir temp_{"data_paths_test"};
  const fs::path root_ = fs::weakly_canonical(temp_.path());
  const fs::path work_ = root_ / "work";
  const fs::path config_ = root_ / "cfg";
};

TEST_F(DataPathsTest, TheConfigFolderThenTheWorkingFolderThenTheDataFolder) {
  // In a build tree the data folder is build/share/airpilot, links into the source tree.
  const std::string data = DataFolder();
  ASSERT_EQ(data, fs::weakly_canonical(fs::path(AIRPILOT_BINARY_DIR) / "share" / "airpilot"));
  Touch(config_ / "models" / "airframes" / "clover4" / "scene.xml");
  Touch(work_ / "models" / "airframes" / "clover4" / "scene.xml");
  const std::string model = "models/airframes/clover4/scene.xml";
  EXPECT_EQ(FindDataPath(model, config_.string()).found, (config_ / model).string());
  fs::remove(config_ / model);
  EXPECT_EQ(FindDataPath(model, config_.string()).found, (work_ / model).string());
  fs::remove(work_ / model);
  const DataPathSearch shipped = FindDataPath(model, config_.string());
  EXPECT_EQ(shipped.found, (fs::path(data) / model).string());
  EXPECT_TRUE(fs::exists(shipped.found));
  const DataPathSearch none = FindDataPath("no/such.xml", config_.string());
  EXPECT_EQ(none.found, "");
  EXPECT_EQ(none.NotFound(), "no such file (tried " + (config_ / "no/such.xml").string() + ", " +
                                 (work_ / "no/such.xml").string() + ", " + data + "/no/such.xml)");
  // An absolute path is the one place.
  EXPECT_EQ(FindDataPath("/no/such.xml", config_.string()).tried,
            std::vector<std::string>{"/no/such.xml"});
}

TEST_F(DataPathsTest, APathResolvesFromTheFileThatSetIt) {
  // A base in cfg/ names a model beside it; the top file in the root names the base.
  fs::copy(fs::path(AIRPILOT_SOURCE_DIR) / "models" / "airframes" / "clover4", config_ / "mine",
           fs::copy_options::recursive);
  std::ofstream(config_ / "base.toml") << "[model]\npath = \"mine/scene.xml\"\n";
  std::ofstream(root_ / "top.toml") << "base = \"cfg/base.toml\"\n";
  const EnvConfig c = LoadEnvConfig((root_ / "top.toml").string(), {});
  EXPECT_EQ(c.model.path, "mine/scene.xml");  // as written: what run ids hash
  EXPECT_EQ(c.model.folder, config_.string());
  EXPECT_EQ(ResolveModelPath(c.model.path, c.model.folder),
            (config_ / "mine" / "scene.xml").string());
  // A --set is the top file's: from the root, where there is no mine/, then the working folder.
  try {
    LoadEnvConfig((root_ / "top.toml").string(), {"model.path=mine/scene.xml"});
    ADD_FAILURE() << "no error";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(
        what.find("--set model.path=mine/scene.xml: model.path: mine/scene.xml: no such "
                  "file (tried " +
                  (root_ / "mine/scene.xml").string() + ", " + (work_ / "mine/scene.xml").string()),
        std::string::npos)
        << what;
  }
  // The default path has no file's folder: the working folder, then the data folder.
  EXPECT_EQ(LoadEnvConfig("", {}).model.folder, "");
}

}  // namespace
}  // namespace airpilot
