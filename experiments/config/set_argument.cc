#include "experiments/config/set_argument.h"

#include <fmt/format.h>

#include "experiments/config/config_error.h"
#include "experiments/config/param_format.h"
#include "experiments/config/toml_parse.h"

namespace airpilot::config {
namespace {

std::string_view Trim(std::string_view s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  const size_t end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

}  // namespace

std::string SetWhere(std::string_view arg) { return "--set " + std::string(arg); }

SetArgument SplitSetArgument(std::string_view arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string_view::npos) {
    throw ConfigError(SetWhere(arg), "missing '='; expected --set section.key=value");
  }
  const std::string_view key = Trim(arg.substr(0, eq));
  // Keys are PX4-style names without dots, so the last dot separates the (maybe nested) section.
  const size_t dot = key.rfind('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == key.size()) {
    throw ConfigError(SetWhere(arg),
                      fmt::format("key '{}' is not of the form section.key; expected --set "
                                  "section.key=value",
                                  key));
  }
  return {std::string(key.substr(0, dot)), std::string(key.substr(dot + 1)),
          std::string(Trim(arg.substr(eq + 1)))};
}

std::optional<toml::table> ParseSetValue(const Param& param, std::string_view value,
                                         std::string* error) {
  const bool wants_string = param.kind == ParamKind::kString || param.kind == ParamKind::kChoice;
  const bool quoted = !value.empty() && (value.front() == '"' || value.front() == '\'');
  if (wants_string && !quoted) {
    toml::table table;
    table.insert("v", std::string(value));
    return table;
  }
  try {
    toml::table table = ParseToml("v = " + std::string(value) + "\n", "--set");
    // More than one entry means the text smuggled in a second key ("1\nx = 2").
    if (table.size() != 1 || !table.contains("v")) {
      *error =
          fmt::format("'{}' is not a single TOML value; expected {}", value, ExpectedPhrase(param));
      return std::nullopt;
    }
    return table;
  } catch (const toml::parse_error& e) {
    *error = fmt::format("cannot read '{}' as a TOML value ({}); expected {}", value,
                         e.description(), ExpectedPhrase(param));
    return std::nullopt;
  }
}

}  // namespace airpilot::config
