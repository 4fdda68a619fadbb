// Bad config input -> ConfigError (one issue per problem, each with where it came from) -> the
// caller prints what() and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"

namespace airpilot::config {

// One problem in the config: where it is ("file.toml:12:5", "--set cascade.MPC_XY_P=abc",
// "(default)") and what is wrong, starting with the section.key it concerns when there is one.
struct ConfigIssue {
  std::string where;
  std::string message;
};

// Thrown for every bad config input. It carries all problems found, so that a user can fix a
// file in one pass; what() is one line per issue, "where: message".
class ConfigError : public BadInputError {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  ConfigError(std::string where, std::string message);

  // Where the first problem is; the issues() list has the rest.
  std::string where() const;
  const std::vector<ConfigIssue>& issues() const { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

}  // namespace airpilot::config
