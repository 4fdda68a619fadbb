// TOML file or text + "--set section.key=value" overrides -> checked values written into the
// fields the sections point to -> each section's cross-field validate(); all problems found are
// thrown together as one ConfigError.
#pragma once

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.h"
#include "experiments/config/config_error.h"
#include "experiments/config/section.h"

namespace airpilot::config {

// An override a command-line flag stands for (`--wind 3` is disturbances.wind_speed_max=3): arg
// is "section.key=value" as for --set, where names the flag as the user typed it ("--wind nan").
// It is checked exactly like a --set (the key's type, finiteness and range, then the cross-key
// checks), so a flag obeys its key's rules, which live once, in the key's Param.
struct Override {
  std::string arg;
  std::string where;
};

// The most files a chain of bases may have, the file that starts it included: a longer chain is
// refused as too deep, naming the `base` key that goes past it.
constexpr int kMaxBaseFiles = 16;

// Reads the TOML file at path (an empty path means defaults only), then applies sets in order.
// On ConfigError every field is restored to the value it had before the call. Throws
// std::logic_error for programming errors (two sections or keys with the same name).
// A file may start from another: a top-level `base = "other.toml"` (relative to the file) is
// loaded first, then the file's own values override it; bases may have bases (a cycle, a chain
// of more than kMaxBaseFiles files, or a base that is no regular file is a ConfigError naming
// the `base` key's file and line). Top-level tables named in skip_tables are ignored here (they
// belong to another reader, e.g. [sweep]). The flags' overrides come last, after the sets. A
// cross-key check that fails blames the input (file line,
// --set or flag) that set one of the keys it compares last, "(default)" when none was set.
// A path key (ParamList::AddPath) learns the folder its value resolves against: that of the file
// that set it (a base's for a base), the top file's for a --set or a flag; relative_to, when given,
// stands for the top file's folder (a sweep's run, written to its parts folder, resolves as the
// sweep file does).
void LoadConfig(const std::string& path, const std::vector<std::string>& sets,
                std::vector<Section>& sections, const std::set<std::string>& skip_tables = {},
                const std::vector<Override>& flags = {}, const std::string& relative_to = "");

// As LoadConfig, from TOML text; source_name stands for the file in messages ("x.toml:3:1").
void LoadConfigText(std::string_view toml_text, const std::string& source_name,
                    const std::vector<std::string>& sets, std::vector<Section>& sections,
                    const std::set<std::string>& skip_tables = {},
                    const std::vector<Override>& flags = {}, const std::string& relative_to = "");

// The text of a config file; ConfigError naming the path if it cannot be read.
std::string ReadConfigFile(const std::string& path);

}  // namespace airpilot::config
