#include "experiments/config/env_registry.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "experiments/config/config_error.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/toml_writer.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

std::string LoadError(const std::string& path, const std::vector<std::string>& sets) {
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config);
  try {
    config::LoadConfig(path, sets, sections);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(EnvRegistryTest, BuiltinEnvsByNameAndAlias) {
  const EnvRegistry& r = BuiltinEnvs();
  EXPECT_EQ(r.Names(), (std::vector<std::string>{"goto", "pendulum", "track"}));
  ASSERT_NE(r.Find("goto"), nullptr);
  EXPECT_EQ(r.Find("clover"), r.Find("goto"));  // train.env's name for it
  EXPECT_TRUE(r.Find("goto")->drone);
  EXPECT_FALSE(r.Find("pendulum")->drone);
  EXPECT_TRUE(r.Find("track")->drone);
  EXPECT_EQ(r.Find("trak"), nullptr);
  EXPECT_EQ(r.UnknownMessage("gotoo"), "unknown task \"gotoo\"; known: goto, pendulum, track");
}

TEST(EnvRegistryTest, AddRefusesATakenNameOrAMissingFactory) {
  EnvRegistry r = BuiltinEnvs();
  EnvEntry e = *r.Find("pendulum");
  EXPECT_THROW(r.Add(e), std::logic_error);  // pendulum taken
  e.name = "swing";
  e.aliases = {"clover"};
  EXPECT_THROW(r.Add(e), std::logic_error);  // an alias taken
  e.aliases.clear();
  e.make_vec_env = nullptr;
  EXPECT_THROW(r.Add(e), std::logic_error);
}

TEST(EnvRegistryTest, TrainTaskPicksTheEntryAndTrainEnvStillWorks) {
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config);
  config::LoadConfig("", {}, sections);
  EXPECT_EQ(config.env_entry().name, "goto");  // train.env = "clover", the default
  // Empty, train.task is left out of the resolved config: configs written before it keep their
  // text (and their runs their ids).
  EXPECT_EQ(config::ToToml(sections).find("\ntask = "), std::string::npos);

  config::LoadConfig("", {"train.env=pendulum", "pendulum.num_envs=3"}, sections);
  EXPECT_EQ(config.env_entry().name, "pendulum");
  EXPECT_EQ(config.num_envs(), 3);

  RunConfig by_task;
  std::vector<config::Section> task_sections = RunSections(by_task);
  config::LoadConfig("", {"train.task=pendulum", "pendulum.num_envs=2"}, task_sections);
  EXPECT_EQ(by_task.env_entry().name, "pendulum");
  EXPECT_EQ(by_task.num_envs(), 2);
  EXPECT_NE(config::ToToml(task_sections).find("\ntask = \"pendulum\"\n"), std::string::npos);
  const core::EnvSpec spec = by_task.env_entry().spec(by_task);
  EXPECT_EQ(spec.observation_size, 3);
  EXPECT_EQ(spec.action_size, 1);
}

TEST(EnvRegistryTest, AnUnknownTaskNamesTheKeyWhereItIsWrittenAndTheKnownOnes) {
  const std::string by_set = LoadError("", {"train.task=trak"});
  EXPECT_NE(by_set.find("--set train.task=trak"), std::string::npos) << by_set;
  EXPECT_NE(by_set.find("unknown task \"trak\"; known: goto, pendulum"), std::string::npos)
      << by_set;

  const testing::TempDir dir("env_registry_test");
  const std::string path = (dir.path() / "c.toml").string();
  std::ofstream(path) << "[train]\ntimesteps = 100\ntask = \"hover\"\n";
  const std::string in_file = LoadError(path, {});
  EXPECT_NE(in_file.find("c.toml:3"), std::string::npos) << in_file;
  EXPECT_NE(in_file.find("train.task"), std::string::npos) << in_file;
  EXPECT_NE(in_file.find("known: goto, pendulum"), std::string::npos) << in_file;
}

TEST(EnvRegistryTest, TrainTaskAndTrainEnvMustAgree) {
  const std::string why = LoadError("", {"train.env=pendulum", "train.task=goto"});
  EXPECT_NE(why.find("train.task"), std::string::npos) << why;
  EXPECT_NE(why.find("set only train.task"), std::string::npos) << why;
  EXPECT_EQ(LoadError("", {"train.env=pendulum", "train.task=pendulum"}), "");
  EXPECT_EQ(LoadError("", {"train.env=clover", "train.task=goto"}), "");
}

}  // namespace
}  // namespace airpilot
