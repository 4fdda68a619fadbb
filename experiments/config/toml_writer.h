// Sections (their current values) -> resolved config as TOML text, with a comment per key
// giving unit, range and doc; the text loads back to the same values, bit for bit.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <vector>

#include "experiments/config/param_format.h"
#include "experiments/config/section.h"

namespace airpilot::config {

// Every section and key, in the order they were described. Runs store this text so that a run
// can be repeated with exactly its config.
std::string ToToml(const std::vector<Section>& sections);

// ToToml for many configs of one schema (a sweep's runs): each key's comment and "key = " are
// made once and reused while the sections hold the same keys (same names in the same order), so
// a config costs its values only. Write gives ToToml's text, byte for byte.
class TomlWriter {
 public:
  std::string Write(const std::vector<Section>& sections);

 private:
  std::vector<std::string> names_;  // the section and key names the texts were made for
  std::vector<std::string> texts_;  // a section's header, or a key's comment and "key = "
};

// A value read from a TOML file as TOML text that parses back to the same value: strings through
// QuoteTomlString (escaped: "3d", "1.14", "a\"b" stay strings), floats through FormatTomlDouble,
// arrays and inline tables element by element, keys through FormatTomlKey.
std::string FormatTomlNode(const toml::node& node);

// A line of that text that opens a table, "[name]" or "[name.sub]" -> "name" / "name.sub"; ""
// for any other line.
std::string TableOfLine(const std::string& line);

// That text without the named tables (nested ones included: "baselines" drops
// [baselines.paper_pid] too).
std::string WithoutTables(const std::string& toml, const std::vector<std::string>& tables);

}  // namespace airpilot::config
