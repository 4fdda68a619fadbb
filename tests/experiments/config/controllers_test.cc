// The controller table: every name is a valid run.controller and flies an action mode the task
// accepts, so that a sweep over run.controller never builds an env it cannot step.
#include "experiments/config/controllers.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"
#include "experiments/config/config_error.h"
#include "experiments/config/env_setup.h"

namespace airpilot {
namespace {

TEST(ControllersTest, EveryControllerLoadsWithItsActionMode) {
  for (const ControllerInfo& c : Controllers()) {
    const RunConfig config =
        ReadRunConfig("", {"run.controller=" + c.name, "task.action_mode=" + c.action_mode});
    EXPECT_EQ(config.run.controller, c.name);
    EXPECT_EQ(config.env.task.action_mode, c.action_mode);
  }
}

TEST(ControllersTest, UnknownNamesAreRefusedWithTheKnownOnes) {
  EXPECT_THROW(ReadRunConfig("", {"run.controller=nobody"}), config::ConfigError);
  try {
    FindController("nobody");
    ADD_FAILURE() << "no exception";
  } catch (const airpilot::BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("px4-default"), std::string::npos);
  }
  EXPECT_EQ(JoinNames(ControllerNames(true)), "airpilot, steady-state and pure-drl");
  EXPECT_EQ(JoinNames({"a"}, " or "), "a");
}

// The traits the factories and checks dispatch on: a policy controller is built from the policy,
// a fixed one is not, and only fixed-pid and tuned-pid fly baselines.kp/ki/kd.
TEST(ControllersTest, TheTableSaysHowEachControllerIsBuilt) {
  for (const ControllerInfo& c : Controllers()) {
    const bool from_policy =
        c.build == ControllerBuild::kPolicy || c.build == ControllerBuild::kSteadyState;
    EXPECT_EQ(from_policy, c.needs_policy) << c.name;
    EXPECT_EQ(LookupController(c.name), &c);
  }
  EXPECT_EQ(FindController("px4-default").build, ControllerBuild::kPx4Default);
  EXPECT_EQ(FindController("tuned-pid").build, ControllerBuild::kTunedPid);
  EXPECT_EQ(FindController("paper-pid").build, ControllerBuild::kPaperPid);
  EXPECT_EQ(FindController("pure-drl").build, ControllerBuild::kPolicy);
  std::vector<std::string> with_baseline_gains;
  for (const ControllerInfo& c : Controllers()) {
    if (c.flies_baseline_gains()) with_baseline_gains.push_back(c.name);
  }
  EXPECT_EQ(with_baseline_gains, (std::vector<std::string>{"fixed-pid", "tuned-pid"}));
  EXPECT_EQ(LookupController("nobody"), nullptr);
}

}  // namespace
}  // namespace airpilot
