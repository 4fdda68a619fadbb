// [track] through the config layer: the registry's "track" entry, a non-positive period and a
// reference leaving the arena refused at their file line or --set, the section written to the
// resolved TOML only while the track task is chosen.
#include "experiments/config/track_env_entry.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "experiments/config/config_error.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/toml_writer.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

std::string WriteToml(const std::string& name, const std::string& text) {
  const auto path = airpilot::testing::TestTempFolder() / name;  // removed when the test ends
  std::ofstream(path) << text;
  return path.string();
}

std::string ErrorOf(const std::string& path, const std::vector<std::string>& sets) {
  try {
    ReadRunConfig(path, sets);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

std::string Resolved(RunConfig& c) { return config::ToToml(RunSections(c)); }

TEST(TrackEnvEntryTest, TheRegistryHoldsTrackWithItsSpec) {
  const EnvEntry* e = BuiltinEnvs().Find("track");
  ASSERT_NE(e, nullptr);
  RunConfig c = ReadRunConfig("", {"train.task=track", "track.period=10", "track.laps=1"});
  EXPECT_EQ(c.FindEnvEntry(), e);
  const core::EnvSpec spec = e->spec(c);
  EXPECT_EQ(spec.max_episode_steps, 250);  // 1 lap x 10 s x 25 Hz
  EXPECT_EQ(spec.observation_size, 3);
  EXPECT_EQ(spec.action_size, 3);
  EXPECT_EQ(e->vec_env_keys.num_envs, "vec_env.num_envs");  // Python's make_vec_env sets them
  EXPECT_EQ(e->vec_env_keys.seed, "vec_env.seed");
  EXPECT_NE(BuiltinEnvs().UnknownMessage("trak").find("track"), std::string::npos);
}

TEST(TrackEnvEntryTest, ANonPositivePeriodIsRefusedAtItsLineOrSet) {
  const std::string path = WriteToml(
      "period.toml", "[train]\ntask = \"track\"\n[track]\nshape = \"circle\"\nperiod = 0\n");
  std::string e = ErrorOf(path, {});
  EXPECT_NE(e.find(path + ":5"), std::string::npos) << e;
  EXPECT_NE(e.find("track.period"), std::string::npos) << e;
  EXPECT_NE(e.find("must be > 0"), std::string::npos) << e;
  e = ErrorOf("", {"train.task=track", "track.period=-3"});
  EXPECT_NE(e.find("--set track.period=-3"), std::string::npos) << e;
}

TEST(TrackEnvEntryTest, AReferenceLeavingTheArenaIsRefusedNamingTheKeyThatLastPlacedIt) {
  // The figure-eight of size 6 reaches x = -6, beyond the arena's -5.
  const std::string path =
      WriteToml("arena.toml", "[train]\ntask = \"track\"\n[track]\n\nsize = 6\n");
  std::string e = ErrorOf(path, {});
  EXPECT_NE(e.find(path + ":5"), std::string::npos) << e;
  EXPECT_NE(e.find("track.size"), std::string::npos) << e;
  EXPECT_NE(e.find("leaves the arena"), std::string::npos) << e;
  // The same reference fits until an override shrinks the arena: the override is blamed.
  e = ErrorOf("", {"train.task=track", "task.arena_max=[1.5, 15, 6]"});
  EXPECT_NE(e.find("--set task.arena_max"), std::string::npos) << e;
  EXPECT_NE(e.find("leaves the arena"), std::string::npos) << e;
  // Waypoints: the key is waypoints.
  e = ErrorOf("", {"train.task=track", "track.shape=waypoints", "track.waypoints=0 0 1; 0 0 9"});
  EXPECT_NE(e.find("track.waypoints"), std::string::npos) << e;
}

TEST(TrackEnvEntryTest, AnotherTaskNeitherChecksNorWritesTheTrackSection) {
  // goto with a small arena: the default figure-eight would leave it, but goto does not fly it.
  RunConfig c =
      ReadRunConfig("", {"task.arena_max=[1.5, 15, 6]", "task.first_target=[1, 1, 1.5]",
                         "task.target_box_max=[1, 6, 2.5]", "evaluation.target=[1, 1, 1.5]"});
  EXPECT_EQ(Resolved(c).find("[track]"), std::string::npos);
  // Its own checks still hold whatever the task.
  EXPECT_NE(ErrorOf("", {"track.period=0"}).find("track.period"), std::string::npos);
  RunConfig t = ReadRunConfig("", {"train.task=track", "track.shape=circle"});
  const std::string text = Resolved(t);
  ASSERT_NE(text.find("[track]"), std::string::npos);
  EXPECT_NE(text.find("shape = \"circle\""), std::string::npos);
  // The resolved text loads back to the same config.
  const std::string path = WriteToml("resolved.toml", text);
  RunConfig back = ReadRunConfig(path, {});
  EXPECT_EQ(Resolved(back), text);
}

}  // namespace
}  // namespace airpilot
