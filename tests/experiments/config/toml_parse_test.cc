// The nesting bound every TOML text passes before toml++ (which recurses once per level): the
// parts of headers and dotted keys, inline tables and arrays counted together, exactly up to
// kMaxTomlDepth; what strings and comments hold does not count.
#include "experiments/config/toml_parse.h"

#include <gtest/gtest.h>

#include <string>

namespace airpilot::config {
namespace {

std::string Repeat(const std::string& text, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += text;
  return out;
}

// "a.a.a...a" with `parts` parts.
std::string DottedKey(int parts) { return Repeat("a.", parts - 1) + "a"; }

// Where ParseToml refuses `text` as too deep ("line:column"), or "" when it parses.
std::string RefusedAt(const std::string& text) {
  try {
    ParseToml(text, "t.toml");
  } catch (const toml::parse_error& e) {
    EXPECT_NE(std::string(e.description()).find("nested deeper than 32 levels"), std::string::npos)
        << e.description();
    EXPECT_EQ(*e.source().path, "t.toml");
    return std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column);
  }
  return "";
}

// The 100 KB file that crashed `airpilot config`: refused at the dot that goes one level too deep.
TEST(TomlParseTest, ADottedKeyOf40000PartsIsRefusedAtItsLine) {
  const std::string text = "# a comment\n[task]\n" + DottedKey(40000) + " = 1\n";
  // [task] is level 1; the key's 32nd part (after its 31st dot, column 62) is level 33.
  EXPECT_EQ(RefusedAt(text), "3:62");
  EXPECT_EQ(RefusedAt("v = " + Repeat("[", 40000) + "\n"), "1:36");
  EXPECT_EQ(RefusedAt("v = " + Repeat("{a = ", 20000) + "\n"), "1:81");
  EXPECT_EQ(RefusedAt("[" + DottedKey(40000) + "]\n"), "1:65");
}

TEST(TomlParseTest, TheBoundIsExactForEachKindOfNesting) {
  EXPECT_EQ(RefusedAt(DottedKey(32) + " = 1\n"), "");
  EXPECT_NE(RefusedAt(DottedKey(33) + " = 1\n"), "");
  EXPECT_EQ(RefusedAt("[" + DottedKey(31) + "]\nx = 1\n"), "");
  EXPECT_EQ(RefusedAt("[" + DottedKey(32) + "]\nx = 1\n"), "2:1");
  EXPECT_EQ(RefusedAt("[[" + DottedKey(30) + "]]\nx = 1\n"), "");  // the array is a level too
  EXPECT_EQ(RefusedAt("[[" + DottedKey(31) + "]]\nx = 1\n"), "2:1");
  EXPECT_EQ(RefusedAt("v = " + Repeat("[", 31) + Repeat("]", 31) + "\n"), "");
  EXPECT_NE(RefusedAt("v = " + Repeat("[", 32) + Repeat("]", 32) + "\n"), "");
  // v, then each "{a =" two levels: 1 + 2 x 15 + 1 for the array.
  EXPECT_EQ(RefusedAt("v = " + Repeat("{a = ", 15) + "[1]" + Repeat("}", 15) + "\n"), "");
  EXPECT_NE(RefusedAt("v = " + Repeat("{a = ", 15) + "[[1]]" + Repeat("}", 15) + "\n"), "");
  // Closing a container gives its levels back: siblings do not add up.
  std::string siblings = "v = [" + Repeat("[[[[[[[[[[]]]]]]]]]], ", 100) + "]\n";
  for (int i = 0; i < 100; ++i)
    siblings += "[t" + std::to_string(i) + "]\n" + DottedKey(31) + " = 1\n";
  EXPECT_EQ(RefusedAt(siblings), "");
  const toml::table t = ParseToml("[a.b]\nc.d = [[1, {e.f = 2}]]\n", "t.toml");
  EXPECT_EQ(t.at_path("a.b.c.d[0][1].e.f").value<int>(), 2);
}

TEST(TomlParseTest, WhatStringsAndCommentsHoldDoesNotCount) {
  const std::string deep = Repeat("[{.", 100);
  const std::string text = "s = \"" + deep + "\\\"" + deep + "\" # " + deep + "\n" + "l = '" +
                           deep + "'\n" + "m = \"\"\"\n" + deep + "\n\\\"\"\"" + deep + "\"\"\"\n" +
                           "n = '''" + deep + "\n" + deep + "''''\n" + "'" + DottedKey(100) +
                           "' = 1\n" + "\"" + DottedKey(99) + "\".x = 2\n" + "[\"" + DottedKey(98) +
                           "\"]\n" + "k = {\"" + deep + "\" = [\"" + deep + "\"]}\n";
  EXPECT_EQ(RefusedAt(text), "");
  const toml::table t = ParseToml(text, "t.toml");
  EXPECT_EQ(t["s"].value<std::string>(), deep + "\"" + deep);
  EXPECT_EQ(t["n"].value<std::string>(), deep + "\n" + deep + "'");
}

// Bad TOML is toml++'s to report (with its own message), whatever the scan made of it.
TEST(TomlParseTest, ASyntaxErrorIsStillTomlsOwn) {
  try {
    ParseToml("a = \"open\nb = [1,\n", "t.toml");
    FAIL();
  } catch (const toml::parse_error& e) {
    EXPECT_EQ(std::string(e.description()).find("nested deeper"), std::string::npos);
  }
}

}  // namespace
}  // namespace airpilot::config
