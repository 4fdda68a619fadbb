#include "experiments/config/config_loader.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "tests/experiments/config/test_params.h"
#include "tests/support/temp_dir.h"

namespace airpilot::config {
namespace {

using testing::TestConfig;

const std::string kDataDir = std::string(AIRPILOT_SOURCE_DIR) + "/tests/data/config/";

// Loads text that must fail and returns the error, so tests can check its where() and what().
ConfigError LoadError(TestConfig& config, std::string_view text,
                      const std::vector<std::string>& sets = {}) {
  try {
    LoadConfigText(text, "t.toml", sets, config.sections);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return ConfigError("", "no error");
}

// gmock's HasSubstr is not linked into the test binaries; this says the same on failure.
::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "'\n does not contain '" << part << "'";
}

// The message of loading a file that must fail.
std::string LoadErrorOfFile(TestConfig& config, const std::string& path) {
  try {
    LoadConfig(path, {}, config.sections);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for " << path;
  return "";
}

std::string Message(TestConfig& config, std::string_view text,
                    const std::vector<std::string>& sets = {}) {
  return LoadError(config, text, sets).what();
}

TEST(ConfigLoaderTest, DefaultsWhenNoFile) {
  TestConfig config;
  LoadConfig("", {}, config.sections);
  EXPECT_EQ(config.gains.MPC_XY_P, 0.95);
  EXPECT_EQ(config.gains.MPC_LOOPS, 4);
  EXPECT_TRUE(config.gains.MPC_USE_FF);
  EXPECT_EQ(config.task.wind_mode, "none");
  EXPECT_EQ(config.task.target, (Vec3Param{0.0, 0.0, 1.5}));
}

TEST(ConfigLoaderTest, LoadsEveryKind) {
  TestConfig config;
  LoadConfigText(R"(
[cascade]
MPC_XY_P = 2          # an integer is fine for a double
MPC_XY_VEL_MAX = 15.5
MPC_LOOPS = 6
MPC_USE_FF = false

[task]
name = "reach"
wind_mode = "constant"
target = [1, -2.5, 3.0]
tolerance = 0.25
)",
                 "t.toml", {}, config.sections);
  EXPECT_EQ(config.gains.MPC_XY_P, 2.0);
  EXPECT_EQ(config.gains.MPC_XY_VEL_MAX, 15.5);
  EXPECT_EQ(config.gains.MPC_XY_CRUISE, 5.0);  // untouched keys keep their defaults
  EXPECT_EQ(config.gains.MPC_LOOPS, 6);
  EXPECT_FALSE(config.gains.MPC_USE_FF);
  EXPECT_EQ(config.task.name, "reach");
  EXPECT_EQ(config.task.wind_mode, "constant");
  EXPECT_EQ(config.task.target, (Vec3Param{1.0, -2.5, 3.0}));
  EXPECT_EQ(config.task.tolerance, 0.25);
}

TEST(ConfigLoaderTest, LoadsFile) {
  TestConfig config;
  LoadConfig(kDataDir + "sample.toml", {}, config.sections);
  EXPECT_EQ(config.gains.MPC_XY_P, 1.5);
  EXPECT_EQ(config.gains.MPC_LOOPS, 8);
  EXPECT_EQ(config.task.wind_mode, "turbulent");
  EXPECT_EQ(config.task.target, (Vec3Param{1.0, 2.5, 3.0}));
}

TEST(ConfigLoaderTest, FileErrorsNameTheFile) {
  TestConfig config;
  const std::string path = kDataDir + "unknown_key.toml";
  try {
    LoadConfig(path, {}, config.sections);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), path + ":2:1");
    EXPECT_TRUE(Contains(e.what(), "did you mean 'MPC_XY_P'"));
  }
}

TEST(ConfigLoaderTest, MissingFileNamesTheFile) {
  TestConfig config;
  const std::string path = kDataDir + "no_such_file.toml";
  try {
    LoadConfig(path, {}, config.sections);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), path);
    EXPECT_TRUE(Contains(e.what(), path));
    EXPECT_TRUE(Contains(e.what(), "no such file"));
  }
}

TEST(ConfigLoaderTest, SyntaxErrorHasPositionAndDescription) {
  TestConfig config;
  const ConfigError e = LoadError(config, "[cascade]\nMPC_XY_P = \n");
  EXPECT_EQ(e.where(), "t.toml:2:12");
  EXPECT_TRUE(Contains(e.what(), "expected value"));
}

TEST(ConfigLoaderTest, UnknownKeySuggestsClosest) {
  TestConfig config;
  const ConfigError e = LoadError(config, "[cascade]\nMPC_XY_P = 1.0\nMPC_XY_PP = 2.0\n");
  EXPECT_EQ(e.where(), "t.toml:3:1");
  EXPECT_EQ(std::string(e.what()),
            "t.toml:3:1: unknown key 'MPC_XY_PP' in [cascade]; did you mean 'MPC_XY_P'?");
}

TEST(ConfigLoaderTest, UnknownKeyCaseSlipIsSuggested) {
  TestConfig config;
  EXPECT_TRUE(Contains(Message(config, "[cascade]\nmpc_xy_p = 1.0\n"), "did you mean 'MPC_XY_P'"));
}

TEST(ConfigLoaderTest, UnknownKeyWithoutCloseMatchListsValidKeys) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[task]\n  banana = 1\n"),
            "t.toml:2:3: unknown key 'banana' in [task]; valid keys: 'name', 'wind_mode', "
            "'target', 'tolerance', 'tiny', 'free'");
}

TEST(ConfigLoaderTest, UnknownTableSuggestsClosest) {
  TestConfig config;
  EXPECT_EQ(Message(config, "\n[cascad]\nMPC_XY_P = 1.0\n"),
            "t.toml:2:2: unknown table [cascad]; did you mean [cascade]?");
}

TEST(ConfigLoaderTest, UnknownSubTable) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[task.sub]\n"),
            "t.toml:1:7: unknown table [task.sub]; there are no tables under [task]");
}

TEST(ConfigLoaderTest, TopLevelParamSaysWhereItBelongs) {
  TestConfig config;
  EXPECT_EQ(Message(config, "MPC_XY_P = 1.0\n"),
            "t.toml:1:1: unknown key 'MPC_XY_P' outside any section; it belongs in [cascade]");
}

TEST(ConfigLoaderTest, SectionMustBeATable) {
  TestConfig config;
  EXPECT_EQ(Message(config, "cascade = 3\n"),
            "t.toml:1:11: 'cascade' must be a table [cascade], got integer 3");
}

TEST(ConfigLoaderTest, WrongTypeNamesExpectedType) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[cascade]\nMPC_XY_P = \"abc\"\n"),
            "t.toml:2:12: cascade.MPC_XY_P: expected double (a number), got string \"abc\"");
  EXPECT_EQ(Message(config, "[cascade]\nMPC_USE_FF = 1\n"),
            "t.toml:2:14: cascade.MPC_USE_FF: expected bool (true or false), got integer 1");
  EXPECT_EQ(Message(config, "[task]\nname = 7\n"),
            "t.toml:2:8: task.name: expected string, got integer 7");
}

TEST(ConfigLoaderTest, IntRejectsFloat) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[cascade]\nMPC_LOOPS = 1.5\n"),
            "t.toml:2:13: cascade.MPC_LOOPS: expected int (an integer), got float 1.5");
  // Even a float with an integral value: the user meant a count and wrote a measurement.
  EXPECT_TRUE(Contains(Message(config, "[cascade]\nMPC_LOOPS = 2.0\n"), "expected int"));
}

TEST(ConfigLoaderTest, Vec3RejectsWrongLength) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[task]\ntarget = [1, 2]\n"),
            "t.toml:2:10: task.target: expected vec3 (an array of 3 numbers), got array of 2 "
            "elements");
  EXPECT_TRUE(Contains(Message(config, "[task]\ntarget = 1.0\n"), "expected vec3"));
}

TEST(ConfigLoaderTest, Vec3ElementErrorsPointAtTheElement) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[task]\ntarget = [1, \"x\", 3]\n"),
            "t.toml:2:14: task.target[1]: expected a number, got string \"x\"");
  EXPECT_EQ(Message(config, "[task]\ntarget = [0, 0, 11]\n"),
            "t.toml:2:17: task.target[2]: value 11 m is out of range [-10, 10] m");
  EXPECT_EQ(config.task.target, (Vec3Param{0.0, 0.0, 1.5}));  // not half-written
}

TEST(ConfigLoaderTest, ChoiceRejectsUnknownValueListingChoices) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[task]\nwind_mode = \"gust\"\n"),
            "t.toml:2:13: task.wind_mode: \"gust\" is not a valid choice; one of: none, constant, "
            "turbulent");
  EXPECT_TRUE(
      Contains(Message(config, "[task]\nwind_mode = \"constnt\"\n"), "did you mean \"constant\"?"));
  EXPECT_TRUE(Contains(Message(config, "[task]\nwind_mode = 1\n"),
                       "expected choice (a string, one of: none, constant, turbulent)"));
}

TEST(ConfigLoaderTest, OutOfRangeGivesValueRangeAndUnit) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[cascade]\nMPC_XY_P = 50.0\n"),
            "t.toml:2:12: cascade.MPC_XY_P: value 50 1/s is out of range [0, 10] 1/s");
  EXPECT_EQ(Message(config, "[cascade]\nMPC_LOOPS = 0\n"),
            "t.toml:2:13: cascade.MPC_LOOPS: value 0 is out of range [1, 100]");
  EXPECT_EQ(Message(config, "[task]\ntolerance = 0\n"),
            "t.toml:2:13: task.tolerance: value 0 m is out of range [1e-09, 1] m");
}

TEST(ConfigLoaderTest, NonFiniteRejectedEvenWhenUnbounded) {
  TestConfig config;
  EXPECT_EQ(Message(config, "[task]\nfree = nan\n"),
            "t.toml:2:8: task.free: value nan is not finite");
  EXPECT_EQ(Message(config, "[task]\nfree = -inf\n"),
            "t.toml:2:8: task.free: value -inf is not finite");
  EXPECT_TRUE(Contains(Message(config, "[task]\ntarget = [0, inf, 1]\n"), "is not finite"));
}

TEST(ConfigLoaderTest, ReportsAllFileErrorsInFileOrder) {
  TestConfig config;
  // toml++ iterates keys alphabetically; the report must follow the file instead.
  EXPECT_EQ(Message(config, "[task]\ntolerance = 5\nname = 1\n[cascade]\nZZZ = 1\nMPC_XY_P = -1\n"),
            "t.toml:2:13: task.tolerance: value 5 m is out of range [1e-09, 1] m\n"
            "t.toml:3:8: task.name: expected string, got integer 1\n"
            "t.toml:5:1: unknown key 'ZZZ' in [cascade]; valid keys: 'MPC_XY_P', "
            "'MPC_XY_VEL_MAX', 'MPC_XY_CRUISE', 'MPC_LOOPS', 'MPC_USE_FF'\n"
            "t.toml:6:12: cascade.MPC_XY_P: value -1 1/s is out of range [0, 10] 1/s");
}

TEST(ConfigLoaderTest, FailedLoadLeavesFieldsUnchanged) {
  TestConfig config;
  LoadError(config, "[cascade]\nMPC_XY_P = 3.0\nMPC_LOOPS = 1.5\n[task]\nname = \"x\"\n");
  EXPECT_EQ(config.gains.MPC_XY_P, 0.95);
  EXPECT_EQ(config.task.name, "hover");
}

TEST(ConfigLoaderTest, SetOverridesFileInOrder) {
  TestConfig config;
  LoadConfigText("[cascade]\nMPC_XY_P = 1.0\n[task]\nwind_mode = \"none\"\n", "t.toml",
                 {"cascade.MPC_XY_P=2.0", "cascade.MPC_XY_P=1.2", "task.target=[5,5,1.5]",
                  "task.wind_mode=constant", "task.name=\"a b\"", "cascade.MPC_USE_FF=false",
                  " cascade.MPC_LOOPS = 10 "},
                 config.sections);
  EXPECT_EQ(config.gains.MPC_XY_P, 1.2);
  EXPECT_EQ(config.task.target, (Vec3Param{5.0, 5.0, 1.5}));
  EXPECT_EQ(config.task.wind_mode, "constant");
  EXPECT_EQ(config.task.name, "a b");
  EXPECT_FALSE(config.gains.MPC_USE_FF);
  EXPECT_EQ(config.gains.MPC_LOOPS, 10);
}

TEST(ConfigLoaderTest, SetWithoutFile) {
  TestConfig config;
  LoadConfig("", {"task.name=bare words stay text", "task.wind_mode='turbulent'"}, config.sections);
  EXPECT_EQ(config.task.name, "bare words stay text");
  EXPECT_EQ(config.task.wind_mode, "turbulent");
}

TEST(ConfigLoaderTest, SetErrorsNameTheArgument) {
  TestConfig config;
  const ConfigError e = LoadError(config, "", {"cascade.MPC_XY_P=abc"});
  EXPECT_EQ(e.where(), "--set cascade.MPC_XY_P=abc");
  EXPECT_TRUE(Contains(e.what(),
                       "--set cascade.MPC_XY_P=abc: cascade.MPC_XY_P: cannot read "
                       "'abc' as a TOML value"));
  EXPECT_TRUE(Contains(e.what(), "expected double (a number)"));

  EXPECT_EQ(Message(config, "", {"cascade.MPC_LOOPS=1.5"}),
            "--set cascade.MPC_LOOPS=1.5: cascade.MPC_LOOPS: expected int (an integer), got "
            "float 1.5");
  EXPECT_EQ(Message(config, "", {"task.target=[1,2]"}),
            "--set task.target=[1,2]: task.target: expected vec3 (an array of 3 numbers), got "
            "array of 2 elements");
  EXPECT_EQ(Message(config, "", {"cascade.MPC_XY_P=11"}),
            "--set cascade.MPC_XY_P=11: cascade.MPC_XY_P: value 11 1/s is out of range [0, 10] "
            "1/s");
  EXPECT_TRUE(Contains(Message(config, "", {"task.wind_mode=gust"}),
                       "--set task.wind_mode=gust: task.wind_mode: \"gust\" is not a valid "
                       "choice; one of: none, constant, turbulent"));
  EXPECT_TRUE(Contains(Message(config, "", {"cascade.MPC_XY_P=1\nMPC_LOOPS = 2"}),
                       "is not a single TOML value"));
}

TEST(ConfigLoaderTest, SetMalformedOrUnknownKeys) {
  TestConfig config;
  EXPECT_EQ(Message(config, "", {"cascade.MPC_XY_P"}),
            "--set cascade.MPC_XY_P: missing '='; expected --set section.key=value");
  EXPECT_TRUE(Contains(Message(config, "", {"MPC_XY_P=1"}), "not of the form section.key"));
  EXPECT_EQ(Message(config, "", {"cascad.MPC_XY_P=1"}),
            "--set cascad.MPC_XY_P=1: unknown section 'cascad'; did you mean 'cascade'?");
  EXPECT_EQ(Message(config, "", {"cascade.MPC_XY_PP=1"}),
            "--set cascade.MPC_XY_PP=1: unknown key 'MPC_XY_PP' in [cascade]; did you mean "
            "'MPC_XY_P'?");
}

TEST(ConfigLoaderTest, ReportsFileAndSetErrorsTogether) {
  TestConfig config;
  const ConfigError e =
      LoadError(config, "[cascade]\nMPC_XY_P = \"x\"\n", {"cascade.MPC_LOOPS=abc", "task.nope=1"});
  ASSERT_EQ(e.issues().size(), 3u);
  EXPECT_EQ(e.issues()[0].where, "t.toml:2:12");
  EXPECT_EQ(e.issues()[1].where, "--set cascade.MPC_LOOPS=abc");
  EXPECT_EQ(e.issues()[2].where, "--set task.nope=1");
}

TEST(ConfigLoaderTest, ValidationListsAllProblemsWithOrigins) {
  TestConfig config;
  const ConfigError e = LoadError(config, "[cascade]\nMPC_XY_VEL_MAX = 3.0\n  MPC_LOOPS = 3\n",
                                  {"task.target=[0, 0, 0.05]", "task.tolerance=0.5"});
  // CRUISE (default 5) now exceeds VEL_MAX, which the file set: the file's line is blamed, not
  // "(default)". LOOPS was set in the file; target and then tolerance by --set: the later one,
  // which made them disagree, is blamed.
  EXPECT_EQ(std::string(e.what()),
            "t.toml:2:1: cascade.MPC_XY_CRUISE: must not exceed MPC_XY_VEL_MAX\n"
            "t.toml:3:3: cascade.MPC_LOOPS: must be even\n"
            "--set task.tolerance=0.5: task.target: z must be at least tolerance");
  EXPECT_EQ(e.where(), "t.toml:2:1");
  EXPECT_EQ(config.gains.MPC_XY_VEL_MAX, 12.0);  // restored after the failed load
}

// A flag's override is checked like a --set, after the sets, and named by the flag as typed.
TEST(ConfigLoaderTest, FlagOverridesAreCheckedLikeSetsAndNamedByTheirFlag) {
  TestConfig config;
  LoadConfigText("", "t.toml", {"cascade.MPC_XY_P=1"}, config.sections, {},
                 {{"cascade.MPC_XY_P=2", "--gain 2"}});
  EXPECT_EQ(config.gains.MPC_XY_P, 2.0);  // the flag comes after the --set
  try {
    LoadConfigText("", "t.toml", {}, config.sections, {},
                   {{"cascade.MPC_XY_P=nan", "--gain nan"},
                    {"cascade.MPC_XY_CRUISE=nan", "--gain nan"},
                    {"task.target=[0, 0, -inf]", "--target 0,0,-inf"}});
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    // One flag standing for two keys is reported once, on the first.
    EXPECT_EQ(std::string(e.what()),
              "--gain nan: cascade.MPC_XY_P: value nan is not finite\n"
              "--target 0,0,-inf: task.target[2]: value -inf is not finite");
  }
  EXPECT_EQ(config.gains.MPC_XY_P, 2.0);  // restored after the failed load
}

// A cross-key check that a flag broke names the flag, though the key it reports was not set.
TEST(ConfigLoaderTest, CrossKeyErrorsNameTheFlagThatBrokeThem) {
  TestConfig config;
  try {
    LoadConfigText("[cascade]\nMPC_XY_CRUISE = 5.0\n", "t.toml", {"cascade.MPC_XY_P=1"},
                   config.sections, {}, {{"cascade.MPC_XY_VEL_MAX=2", "--speed 2"}});
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--speed 2: cascade.MPC_XY_CRUISE: must not exceed MPC_XY_VEL_MAX");
  }
}

TEST(ConfigLoaderTest, ValidationSkippedWhileValuesAreBad) {
  TestConfig config;
  // LOOPS = 3 would fail validation, but the bad P is the only thing worth reporting first.
  EXPECT_EQ(Message(config, "[cascade]\nMPC_LOOPS = 3\nMPC_XY_P = true\n"),
            "t.toml:3:12: cascade.MPC_XY_P: expected double (a number), got bool true");
}

TEST(ConfigLoaderTest, NestedSectionNames) {
  double lr = 3e-4;
  int epochs = 10;
  std::vector<Section> sections(2);
  sections[0].name = "agent";
  sections[0].params.Add("epochs", epochs, "", 1, 1000, "PPO epochs");
  sections[1].name = "agent.ppo";
  sections[1].params.Add("lr", lr, "", 0.0, 1.0, "Learning rate");
  LoadConfigText("[agent]\nepochs = 5\n[agent.ppo]\nlr = 1e-3\n", "n.toml", {"agent.ppo.lr=2e-3"},
                 sections);
  EXPECT_EQ(epochs, 5);
  EXPECT_EQ(lr, 2e-3);
  try {
    LoadConfigText("[agent.ppp]\nlr = 1\n", "n.toml", {}, sections);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "n.toml:1:8: unknown table [agent.ppp]; did you mean "
              "[agent.ppo]?");
  }
}

TEST(ConfigLoaderTest, DuplicateNamesAreProgrammingErrors) {
  double a = 0, b = 0;
  std::vector<Section> sections(1);
  sections[0].name = "s";
  sections[0].params.Add("x", a, "", 0, 1, "");
  sections[0].params.Add("x", b, "", 0, 1, "");
  EXPECT_THROW(LoadConfigText("", "d.toml", {}, sections), std::logic_error);
}

// toml++ recursed once per part of a 40,000-part dotted key (a segfault): the depth is bounded
// before it parses, and a text past the bound is bad input at its line, like a syntax error.
TEST(ConfigLoaderTest, ATextNestedTooDeepIsRefusedAtItsLine) {
  TestConfig config;
  std::string key = "a";
  for (int i = 1; i < 40000; ++i) key += ".a";
  const ConfigError e = LoadError(config, "[cascade]\n" + key + " = 1\n");
  EXPECT_EQ(e.where(), "t.toml:2:62");
  EXPECT_TRUE(Contains(e.what(), "nested deeper than 32 levels"));
  // A --set value is TOML too.
  const std::string deep(40000, '[');
  EXPECT_TRUE(Contains(Message(config, "", {"task.target=" + deep}), "nested deeper than 32"));
}

std::string WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

// A chain of bases longer than kMaxBaseFiles is too deep, not a cycle; a cycle names its files;
// each is bad input at the file and line of the `base` key that goes too far.
TEST(ConfigLoaderTest, ABaseChainTooDeepOrInACycleNamesTheBaseKey) {
  const airpilot::testing::TempDir dir("config_loader_test");
  TestConfig config;
  for (int i = 0; i <= kMaxBaseFiles; ++i) {  // f0 -> f1 -> ... -> f16: 17 files
    const std::string base = i < kMaxBaseFiles ? fmt::format("base = \"f{}.toml\"\n", i + 1) : "";
    WriteFile(dir / fmt::format("f{}.toml", i),
              base + fmt::format("[cascade]\nMPC_LOOPS = {}\n", i + 1));
  }
  LoadConfig((dir / "f1.toml").string(), {}, config.sections);  // 16 files: the most there may be
  EXPECT_EQ(config.gains.MPC_LOOPS, 2);
  try {
    LoadConfig((dir / "f0.toml").string(), {}, config.sections);
    FAIL() << "17 files of bases were loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), (dir / "f15.toml").string() + ":1:8");
    EXPECT_TRUE(
        Contains(e.what(), "base 'f16.toml': the chain of bases is too deep (more than 16 files"));
    EXPECT_FALSE(Contains(e.what(), "cycle"));
  }
  EXPECT_EQ(config.gains.MPC_LOOPS, 2);  // left as it was

  WriteFile(dir / "a.toml", "base = \"b.toml\"\n");
  WriteFile(dir / "b.toml", "base = \"./sub/../a.toml\"\n");
  try {
    LoadConfig((dir / "a.toml").string(), {}, config.sections);
    FAIL() << "a cycle of bases was loaded";
  } catch (const ConfigError& e) {
    const std::string a = (dir / "a.toml").string(), b = (dir / "b.toml").string();
    EXPECT_EQ(e.where(), b + ":1:8");
    EXPECT_TRUE(Contains(e.what(), "makes a cycle of bases: " + a + " -> " + b + " -> " + a));
  }
}

// A base that names a folder or a device is no regular file (the CLI's wording for any input
// that is not one), not "no such file"; it is refused without being read.
TEST(ConfigLoaderTest, ABaseThatIsAFolderOrADeviceIsNoRegularFile) {
  const airpilot::testing::TempDir dir("config_loader_test");
  std::filesystem::create_directories(dir / "sub");
  TestConfig config;
  for (const std::string& base : {std::string("sub"), std::string("/dev/zero")}) {
    const std::string file = WriteFile(dir / "c.toml", "\nbase = \"" + base + "\"\n");
    try {
      LoadConfig(file, {}, config.sections);
      FAIL() << base;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.where(), file + ":2:8");
      EXPECT_TRUE(Contains(e.what(), "is not a regular file (a folder or a device)"));
      EXPECT_FALSE(Contains(e.what(), "no such file"));
    }
  }
  const std::string missing = WriteFile(dir / "m.toml", "base = \"none.toml\"\n");
  EXPECT_TRUE(Contains(LoadErrorOfFile(config, missing), "no such file"));
}

// A TomlParam's reader gets the node itself, once per file that sets it (bases first), and its
// error is reported at the node it names; --set refuses such a key; an unknown key or table close
// to it is suggested. A section's check refuses a value that passed its kind's checks, at the
// value.
TEST(ConfigLoaderTest, TomlParamsAndChecksAreReadAndReportedLikeParams) {
  const airpilot::testing::TempDir dir("config_loader_test");
  std::string label = "none";
  std::vector<std::string> seen;
  std::vector<Section> sections(1);
  sections[0].name = "s";
  sections[0].params.Add("label", label, "a label");
  sections[0].check = [](const Param& p) -> std::optional<std::string> {
    if (*static_cast<const std::string*>(p.ptr) == "bad") return std::string("may not be \"bad\"");
    return std::nullopt;
  };
  sections[0].toml_params.push_back(
      {"any", "any TOML", [&seen](const toml::node& node) -> std::optional<ValueError> {
         if (node.is_boolean()) return ValueError{"[0]", "no booleans here", node.source()};
         seen.push_back(DescribeNode(node));
         return std::nullopt;
       }});
  WriteFile(dir / "base.toml", "[s]\nany = [1, 2]\n");
  LoadConfig(
      WriteFile(dir / "top.toml", "base = \"base.toml\"\n[s]\nany = \"x\"\nlabel = \"ok\"\n"), {},
      sections);
  EXPECT_EQ(seen, (std::vector<std::string>{"array of 2 elements", "string \"x\""}));
  EXPECT_EQ(label, "ok");
  try {
    LoadConfigText("[s]\nany = true\nlabel = \"bad\"\nan = 1\n[s.anx]\n", "t.toml", {"s.any=1"},
                   sections);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "t.toml:2:7: s.any[0]: no booleans here\n"
              "t.toml:3:9: s.label: may not be \"bad\"\n"
              "t.toml:4:1: unknown key 'an' in [s]; did you mean 'any'?\n"
              "t.toml:5:4: unknown table [s.anx]; did you mean [s.any]?\n"
              "--set s.any=1: s.any: is set in the config file only, not with --set");
  }
  EXPECT_EQ(label, "ok");  // restored
}

}  // namespace
}  // namespace airpilot::config
