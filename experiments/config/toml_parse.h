// TOML text -> a scan of its nesting depth (no recursion) -> toml++'s parser. toml++ recurses once
// per level (a dotted key of 40,000 parts overflows the stack), so every TOML text the program
// reads goes through ParseToml, never toml::parse itself.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace airpilot::config {

// The deepest nesting a TOML text may have: the parts of a [table.header] and of a dotted key,
// plus the inline tables and arrays around a value, counted together (`[a.b] c.d = [[1]]` is 6).
// The deepest real config key has 3; a sweep's vector axis about 6.
constexpr int kMaxTomlDepth = 32;

// As toml++'s parse(text, source_name), but a text nested deeper than kMaxTomlDepth is refused
// before toml++ sees it, with a toml::parse_error at the line and column where it gets too deep
// (so callers report it as any other syntax error). The scan is linear in the text's length.
toml::table ParseToml(std::string_view text, std::string_view source_name);

}  // namespace airpilot::config
