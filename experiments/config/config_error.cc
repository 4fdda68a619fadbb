#include "experiments/config/config_error.h"

#include <utility>

namespace airpilot::config {
namespace {

std::string JoinIssues(const std::vector<ConfigIssue>& issues) {
  std::string text;
  for (const ConfigIssue& issue : issues) {
    if (!text.empty()) text += '\n';
    text += issue.where.empty() ? issue.message : issue.where + ": " + issue.message;
  }
  return text;
}

}  // namespace

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : BadInputError(JoinIssues(issues)), issues_(std::move(issues)) {}

ConfigError::ConfigError(std::string where, std::string message)
    : ConfigError(std::vector<ConfigIssue>{{std::move(where), std::move(message)}}) {}

std::string ConfigError::where() const { return issues_.empty() ? "" : issues_.front().where; }

}  // namespace airpilot::config
