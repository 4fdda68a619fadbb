#include "experiments/config/toml_writer.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "experiments/config/config_loader.h"
#include "experiments/config/markdown_writer.h"
#include "tests/experiments/config/test_params.h"

namespace airpilot::config {
namespace {

using testing::TestConfig;

uint64_t Bits(double v) { return std::bit_cast<uint64_t>(v); }

void ExpectSameBits(const TestConfig& a, const TestConfig& b) {
  EXPECT_EQ(Bits(a.gains.MPC_XY_P), Bits(b.gains.MPC_XY_P));
  EXPECT_EQ(Bits(a.gains.MPC_XY_VEL_MAX), Bits(b.gains.MPC_XY_VEL_MAX));
  EXPECT_EQ(Bits(a.gains.MPC_XY_CRUISE), Bits(b.gains.MPC_XY_CRUISE));
  EXPECT_EQ(a.gains.MPC_LOOPS, b.gains.MPC_LOOPS);
  EXPECT_EQ(a.gains.MPC_USE_FF, b.gains.MPC_USE_FF);
  EXPECT_EQ(a.task.name, b.task.name);
  EXPECT_EQ(a.task.wind_mode, b.task.wind_mode);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(Bits(a.task.target[k]), Bits(b.task.target[k])) << k;
  EXPECT_EQ(Bits(a.task.tolerance), Bits(b.task.tolerance));
  EXPECT_EQ(Bits(a.task.tiny), Bits(b.task.tiny));
  EXPECT_EQ(Bits(a.task.free), Bits(b.task.free));
}

TEST(TomlWriterTest, RoundTripsDefaults) {
  TestConfig original;
  TestConfig reloaded;
  reloaded.gains.MPC_XY_P = 3.0;  // must be overwritten by the printed text
  LoadConfigText(ToToml(original.sections), "resolved.toml", {}, reloaded.sections);
  ExpectSameBits(original, reloaded);
}

TEST(TomlWriterTest, RoundTripsAwkwardValuesBitForBit) {
  TestConfig original;
  original.gains.MPC_XY_P = 0.1;
  original.gains.MPC_XY_VEL_MAX = 1.0 / 3.0;
  original.gains.MPC_XY_CRUISE = 0.1 + 0.2;  // 0.30000000000000004
  original.gains.MPC_LOOPS = 100;
  original.gains.MPC_USE_FF = false;
  original.task.name = "quote \" backslash \\ tab \t newline \n bell \x07 ünï";
  original.task.wind_mode = "turbulent";
  original.task.target = {-0.0, std::nextafter(-10.0, 0.0), 9.999999999999998};
  original.task.tolerance = std::numeric_limits<double>::denorm_min() + 1e-9;
  original.task.tiny = 1e-7;
  original.task.free = -1.2345678901234567e-300;
  TestConfig reloaded;
  const std::string text = ToToml(original.sections);
  LoadConfigText(text, "resolved.toml", {}, reloaded.sections);
  ExpectSameBits(original, reloaded);
  EXPECT_TRUE(std::signbit(reloaded.task.target[0]));
}

TEST(TomlWriterTest, RoundTripsExtremes) {
  // Bounds wide enough for the extremes a double can hold.
  double big = std::numeric_limits<double>::max();
  double small = std::numeric_limits<double>::denorm_min();
  double low = std::numeric_limits<double>::min();
  std::vector<Section> sections(1);
  sections[0].name = "x";
  sections[0].params.Add("big", big, "", 0, std::numeric_limits<double>::infinity(), "");
  sections[0].params.Add("small", small, "", 0, 1, "");
  sections[0].params.Add("low", low, "", 0, 1, "");
  const std::string text = ToToml(sections);
  const double big0 = big, small0 = small, low0 = low;
  big = small = low = 0.5;
  LoadConfigText(text, "x.toml", {}, sections);
  EXPECT_EQ(Bits(big), Bits(big0));
  EXPECT_EQ(Bits(small), Bits(small0));
  EXPECT_EQ(Bits(low), Bits(low0));
}

TEST(TomlWriterTest, PrintsFloatsAsFloatsAndCommentsEveryKey) {
  TestConfig config;
  const std::string text = ToToml(config.sections);
  EXPECT_NE(text.find("[cascade]\n"), std::string::npos) << text;
  EXPECT_NE(
      text.find("# Horizontal speed limit (unit: m/s; range: [0, 20])\nMPC_XY_VEL_MAX = 12.0\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("MPC_LOOPS = 4\n"), std::string::npos) << text;
  EXPECT_NE(text.find("# Wind model (one of: none, constant, turbulent)\nwind_mode = \"none\"\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("target = [0.0, 0.0, 1.5]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("tiny = 1e-07\n"), std::string::npos) << text;
  EXPECT_NE(text.find("# Anything finite (range: any)\nfree = 0.0\n"), std::string::npos) << text;
}

TEST(TomlWriterTest, QuotesKeysAndNestedHeaders) {
  double v = 0.5;
  std::vector<Section> sections(1);
  sections[0].name = "agent.ppo run";
  sections[0].params.Add("odd key", v, "", 0, 1, "line one\nline two");
  const std::string text = ToToml(sections);
  EXPECT_NE(
      text.find("[agent.\"ppo run\"]\n# line one\n# line two (range: [0, 1])\n\"odd key\" = 0.5\n"),
      std::string::npos)
      << text;
}

// A value read from a file, written back (the sweep's stored [sweep] table): strings stay strings
// however they look, floats keep their bits, and the text parses back to the same value.
TEST(TomlWriterTest, FormatsNodesThatParseBackToTheSameValue) {
  const toml::table t = toml::parse(R"(a = ["3d", "1.14", "a\"b", "back\\slash", "\u00e9\u2708",
  "new\nline", " spaced ", "\"quoted\"", "tab\tbell\u0007", "true", ""]
b = [0.1, 1e-300, -0.0, 1.0, 1e22, inf, -inf, 42, -7, true, false]
c = [[5, 5, 1.5], [], {x = 1, "y z" = "w"}]
)");
  for (const char* key : {"a", "b", "c"}) {
    const std::string text = std::string("v = ") + FormatTomlNode(*t.get(key)) + "\n";
    const toml::table back = toml::parse(text);
    EXPECT_EQ(*back.get("v")->as_array(), *t.get(key)->as_array()) << text;
  }
  EXPECT_EQ(FormatTomlNode(*t.get("a")->as_array()->get(0)), "\"3d\"");
  EXPECT_EQ(FormatTomlNode(*t.get("a")->as_array()->get(2)), "\"a\\\"b\"");
  EXPECT_EQ(FormatTomlNode(*t.get("b")->as_array()->get(3)), "1.0");  // still a float
  EXPECT_EQ(FormatTomlNode(*t.get("c")), "[[5, 5, 1.5], [], {x = 1, \"y z\" = \"w\"}]");
  const double tiny = t.get("b")->as_array()->get(1)->value<double>().value();
  const double again = toml::parse("v = " + FormatTomlNode(*t.get("b")->as_array()->get(1)))
                           .get("v")
                           ->value<double>()
                           .value();
  EXPECT_EQ(Bits(tiny), Bits(again));
}

// A TomlWriter reused over configs (a sweep's runs) writes what ToToml does for each, and starts
// again for other sections.
TEST(TomlWriterTest, AReusedWriterWritesWhatToTomlDoes) {
  TomlWriter writer;
  TestConfig a, b;
  b.gains.MPC_XY_P = 0.25;
  b.task.name = "other \"name\"";
  EXPECT_EQ(writer.Write(a.sections), ToToml(a.sections));
  EXPECT_EQ(writer.Write(b.sections), ToToml(b.sections));
  EXPECT_NE(writer.Write(b.sections), ToToml(a.sections));
  const std::vector<Section> fewer(b.sections.begin(), b.sections.end() - 1);
  EXPECT_EQ(writer.Write(fewer), ToToml(fewer));
  std::vector<Section> renamed = b.sections;
  renamed.front().name = "renamed";
  EXPECT_EQ(writer.Write(renamed), ToToml(renamed));
  EXPECT_EQ(writer.Write(a.sections), ToToml(a.sections));
}

TEST(MarkdownWriterTest, TableOfEveryParameter) {
  TestConfig config;
  const std::string md = ToMarkdown(config.sections);
  EXPECT_EQ(md.rfind("| section | key | type | unit | default | range | doc |\n|---|", 0), 0u)
      << md;
  EXPECT_NE(md.find("| cascade | `MPC_XY_P` | double | 1/s | 0.95 | [0, 10] | Horizontal "
                    "position P gain |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| task | `name` | string |  | \"hover\" |  | Task label \\| shown in plots |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| task | `wind_mode` | choice |  | \"none\" | one of: none, constant, "
                    "turbulent | Wind model |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| task | `target` | vec3 | m | [0.0, 0.0, 1.5] | [-10, 10] |"),
            std::string::npos)
      << md;
  // One header, one separator and one row per parameter.
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 2 + 5 + 6);
}

}  // namespace
}  // namespace airpilot::config
