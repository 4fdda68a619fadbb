#include "experiments/cli/flag_overrides.h"

#include <fmt/format.h>

namespace airpilot {

bool FlagOverrides::Add(const std::string& flag, const std::vector<std::string>& keys) {
  if (command_.count(flag) == 0) return false;
  const std::vector<std::string>& parts = command_.get_option(flag)->results();
  const std::string value =
      parts.size() == 1 ? parts[0] : fmt::format("[{}]", fmt::join(parts, ", "));
  for (const std::string& key : keys) AddDerived(Named(flag), key + "=" + value);
  return true;
}

void FlagOverrides::AddDerived(const std::string& where, const std::string& arg) {
  overrides_.push_back({arg, where});
}

std::string FlagOverrides::Named(const std::string& flag) const {
  return fmt::format("{} {}", flag, fmt::join(command_.get_option(flag)->results(), ","));
}

}  // namespace airpilot
