// RunGuarded: the exit code follows what an error means, not which std:: type it happens to be.
#include "experiments/cli/cli_common.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "common/errors.h"
#include "experiments/config/config_error.h"

namespace airpilot {
namespace {

struct Outcome {
  int code;
  std::string stderr_text;
};

Outcome Guarded(const std::function<int()>& body) {
  ::testing::internal::CaptureStderr();
  const int code = RunGuarded("test", body);
  return {code, ::testing::internal::GetCapturedStderr()};
}

TEST(CliCommonTest, BadInputExitsTwoAndABrokenContractIsAnInternalErrorExitingOne) {
  Outcome o = Guarded([]() -> int { throw BadInputError("f.h5: not a results file"); });
  EXPECT_EQ(o.code, kExitBadInput);
  EXPECT_EQ(o.stderr_text, "airpilot test: invalid argument: f.h5: not a results file\n");
  o = Guarded([]() -> int { throw config::ConfigError("f.toml:1:1", "bad"); });
  EXPECT_EQ(o.code, kExitBadInput);
  // A library's own contract check (std::invalid_argument is one, as std::stoi throws it) is a
  // bug: exit 1 naming it an internal error, never the exit 2 that tells the user to fix input.
  o = Guarded([]() -> int { throw std::invalid_argument("stoi"); });
  EXPECT_EQ(o.code, kExitFailure);
  EXPECT_EQ(o.stderr_text, "airpilot test: internal error: stoi\n");
  o = Guarded([]() -> int { throw std::logic_error("VecEnv: num_envs must be at least 1"); });
  EXPECT_EQ(o.code, kExitFailure);
  EXPECT_EQ(o.stderr_text, "airpilot test: internal error: VecEnv: num_envs must be at least 1\n");
  o = Guarded([]() -> int { throw std::runtime_error("disk full"); });
  EXPECT_EQ(o.code, kExitFailure);
  EXPECT_EQ(o.stderr_text, "airpilot test: error: disk full\n");
}

}  // namespace
}  // namespace airpilot
